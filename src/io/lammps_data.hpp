#pragma once
#include <string>

#include "src/dem/box_walls.hpp"
#include "src/particles/particle_store.hpp"

namespace pollen {

/// Writes the particles as a LAMMPS/LIGGGHTS data file (atom_style granular, units si): Atoms
/// "id type diameter density x y z" and Velocities "id vx vy vz wx wy wz", ids from 1, the box
/// bounds as the walls. Used to run LIGGGHTS on exactly the same initial state.
void write_lammps_data(const std::string& path, const ParticleStore& p, const BoxWalls& box,
                       const std::string& title);

}  // namespace pollen
