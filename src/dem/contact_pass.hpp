#pragma once
#include "kernels/contact/linear_spring_dashpot.hpp"
#include "src/dem/box_walls.hpp"
#include "src/dem/neighbour_list.hpp"
#include "src/particles/particle_store.hpp"

namespace pollen {

/// Contact forces and torques on every particle from its neighbour-list partners (particles
/// and walls), written to p.f*, p.t* for the particles that have partners; the others keep the
/// zero force written at the list build (DemSystem::rebuild), since lists are fixed between
/// builds; updates the tangential history in `nl`. Parallel over
/// particles; each particle sums its own contacts in slot order. `uniform_inv_mass` > 0 says
/// that every particle has that inverse mass [1/kg] (a faster path with identical results).
void contact_pass(ParticleStore& p, NeighbourList& nl, const BoxWalls& walls,
                  const LinearSpringDashpot::Coefficients& law, double dt,
                  double uniform_inv_mass = 0.0);

}  // namespace pollen
