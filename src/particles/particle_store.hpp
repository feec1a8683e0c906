#pragma once
// Structure-of-arrays storage of spherical particles. One column per scalar component, so
// that a kernel streams only the components it needs. Positions and velocities are double:
// static contact overlaps (~1e-10 m) must resolve in a 0.2 m box. Radius and inverse mass are
// float: they are per-particle constants, exactly the float values stored, and every
// computation with them is done in double.
#include <cstdint>
#include <vector>
#include <xsimd/xsimd.hpp>

namespace pollen {

template <class T>
using Column = std::vector<T, xsimd::aligned_allocator<T>>;

struct ParticleStore {
  Column<double> x, y, z;     // centre position        [m]
  Column<double> vx, vy, vz;  // velocity (half step)    [m/s]
  Column<double> wx, wy, wz;  // angular velocity        [rad/s]
  Column<double> fx, fy, fz;  // contact force           [N]
  Column<double> tx, ty, tz;  // contact torque          [N m]
  Column<float> radius;       // [m]
  Column<float> inv_mass;     // [1/kg]
  Column<std::uint32_t> id;   // stable id, survives sorting and removal
  // Fluid force (drag, CFD-DEM coupling), held constant between gas steps [N]. Float: it is
  // a smooth field's value, and the same float is summed into the gas (momentum balance).
  // Present only when `has_fluid_force`: a DEM-only run carries none of its 12 B/particle.
  Column<float> ffx, ffy, ffz;
  bool has_fluid_force = false;

  std::size_t size() const { return x.size(); }

  /// Visits every column, so that resizing and permuting cannot forget one.
  template <class F>
  void for_each_column(F&& f) {
    for (auto* c : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz}) f(*c);
    f(radius);
    f(inv_mass);
    f(id);
    if (has_fluid_force) f(ffx), f(ffy), f(ffz);
  }
  /// The columns that carry state across a step (forces and torques are recomputed each step
  /// before use, so a reordering need not move them).
  template <class F>
  void for_each_state_column(F&& f) {
    for (auto* c : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz}) f(*c);
    f(radius);
    f(inv_mass);
    f(id);
    if (has_fluid_force) f(ffx), f(ffy), f(ffz);
  }

  /// Adds the fluid-force columns (zero); no-op if present.
  void enable_fluid_force() {
    if (has_fluid_force) return;
    has_fluid_force = true;
    for (auto* c : {&ffx, &ffy, &ffz}) c->assign(size(), 0.0f);
  }

  void resize(std::size_t n) {
    for_each_column([n](auto& c) { c.resize(n); });
  }

  /// Appends a particle at rest-free state; returns its index. Ids are assigned by the caller.
  std::size_t add(double px, double py, double pz, double r, double mass, std::uint32_t pid);

  /// Bytes held per particle by the columns (capacity, not size).
  std::size_t bytes() const;
};

}  // namespace pollen
