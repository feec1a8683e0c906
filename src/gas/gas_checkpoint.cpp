// GasSolver's checkpoint. A step starts from the fields alone: it copies them to the previous
// time level, and each outer iteration assembles every coefficient system afresh, so the
// fields, the time and the step count are the whole state.
#include "src/gas/gas_solver.hpp"

namespace pollen::gas {

namespace {
template <class Fields, class Visit>
void for_each_field(Fields& f, Visit&& visit) {
  visit("gas.u", f.u);
  visit("gas.v", f.v);
  visit("gas.w", f.w);
  visit("gas.p", f.p);
  visit("gas.k", f.k);
  visit("gas.epsilon", f.epsilon);
  visit("gas.nu_t", f.nu_t);
  visit("gas.void_fraction", f.void_fraction);
  for (int a = 0; a < 3; ++a) {
    visit(a == 0   ? "gas.interphase_force.x"
          : a == 1 ? "gas.interphase_force.y"
                   : "gas.interphase_force.z",
          f.interphase_force[a]);
    visit(a == 0   ? "gas.interphase_drag.x"
          : a == 1 ? "gas.interphase_drag.y"
                   : "gas.interphase_drag.z",
          f.interphase_drag[a]);
  }
}
}  // namespace

void GasSolver::save_state(BinaryWriter& out) const {
  for_each_field(m_f, [&](const char* name, const Field& f) { out.vector(name, f); });
  out.value("gas.time", m_time);
  out.value("gas.steps", m_steps);
}

void GasSolver::load_state(BinaryReader& in) {
  const std::size_t n = m_grid.padded_size();
  for_each_field(m_f, [&](const char* name, Field& f) { in.vector(name, f, n); });
  m_time = in.value<double>("gas.time");
  m_steps = in.value<std::int64_t>("gas.steps");
}

}  // namespace pollen::gas
