#include "src/gas/establish_flow.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace pollen::gas {

namespace {

// A line of progress at most every `interval` of wall time: on a fine grid a steady iteration
// or a time step takes seconds, and a solve that prints nothing for half an hour looks hung.
// Wall time decides only when a line is written, never what is computed.
class ProgressClock {
 public:
  bool due() {
    const auto now = std::chrono::steady_clock::now();
    if (now - m_last < interval) return false;
    m_last = now;
    return true;
  }

 private:
  static constexpr std::chrono::seconds interval{30};
  std::chrono::steady_clock::time_point m_last = std::chrono::steady_clock::now();
};

// Steady iterations until converged, stalled (see the header) or out of iterations.
bool iterate_until_stalled(GasSolver& gas, const EstablishSettings& s, EstablishedFlow& flow,
                           const EstablishProgress& progress, const BetweenSteps& between_steps) {
  double best = HUGE_VAL;
  int best_at = 0;
  ProgressClock clock;
  for (int it = 1; it <= s.max_iterations; ++it) {
    const StepReport r = gas.iterate_steady();
    between_steps();
    flow.iterations = it;
    if (r.converged) return true;
    if (r.residuals.continuity < 0.9 * best) best = r.residuals.continuity, best_at = it;
    if (clock.due())
      progress(fmt::format(
          "steady iteration {}: continuity residual {:.3g}, best {:.3g} at iteration {} (a "
          "stall after {} without a new best below 0.9 x it)",
          it, r.residuals.continuity, best, best_at, s.stall_iterations));
    if (it - best_at >= s.stall_iterations) {
      progress(fmt::format(
          "the steady iterations stalled: continuity residual {:.3g} after {} iterations, no "
          "new best below 0.9 x {:.3g} in the last {} (gas.establish.stall_iterations)",
          r.residuals.continuity, it, best, s.stall_iterations));
      return false;
    }
  }
  progress(fmt::format("the steady iterations did not converge in gas.max_iterations = {}",
                       s.max_iterations));
  return false;
}

// Means of the kinetic energy and of each outlet's flow over one window.
struct WindowMeans {
  double energy = 0.0;
  std::vector<double> outflow;
  int samples = 0;
};

std::vector<std::size_t> outlet_patches(const GasSolver& gas) {
  std::vector<std::size_t> out;
  for (std::size_t n = 0; n < gas.boundaries().patches.size(); ++n)
    if (gas.boundaries().patches[n].kind == PatchKind::outlet) out.push_back(n);
  return out;
}

double inflow(const GasSolver& gas) {
  double q = 0.0;
  for (std::size_t n = 0; n < gas.boundaries().patches.size(); ++n)
    if (gas.boundaries().patches[n].kind == PatchKind::inlet) q -= gas.patch_outflow(n);
  return q;
}

// Time steps until two successive window means agree (see the header).
void step_until_settled(GasSolver& gas, const EstablishSettings& s, EstablishedFlow& flow,
                        const EstablishProgress& progress, const BetweenSteps& between_steps) {
  const auto outlets = outlet_patches(gas);
  const double q_in = std::max(inflow(gas), 1e-300);
  const auto steps_per_window = std::max<std::int64_t>(1, std::llround(s.window / s.dt));
  const auto max_steps = std::llround(s.max_time / s.dt);
  WindowMeans previous, current;
  current.outflow.assign(outlets.size(), 0.0);
  int windows = 0;
  ProgressClock clock;
  for (std::int64_t n = 1; n <= max_steps; ++n) {
    const StepReport r = gas.step(s.dt);
    between_steps();
    flow.transient_steps = n;
    flow.transient_time = double(n) * s.dt;
    if (!r.converged) ++flow.unconverged_steps;
    if (clock.due() && n % steps_per_window != 0)
      progress(fmt::format("t = {:.4f} s: time step {} of the window ending at {} ({} s each)",
                           flow.transient_time, n, (n / steps_per_window + 1) * steps_per_window,
                           s.dt));
    current.energy += gas.kinetic_energy();
    for (std::size_t k = 0; k < outlets.size(); ++k)
      current.outflow[k] += gas.patch_outflow(outlets[k]);
    ++current.samples;
    if (n % steps_per_window != 0) continue;
    current.energy /= current.samples;
    for (double& q : current.outflow) q /= current.samples;
    ++windows;
    if (windows >= 2) {
      flow.energy_change =
          std::abs(current.energy - previous.energy) / std::max(current.energy, 1e-300);
      flow.outlet_change = 0.0;
      for (std::size_t k = 0; k < outlets.size(); ++k)
        flow.outlet_change =
            std::max(flow.outlet_change, std::abs(current.outflow[k] - previous.outflow[k]) / q_in);
    }
    progress(fmt::format(
        "t = {:.3f} s: mean kinetic energy {:.4g} J{}; {} of {} steps short of the tolerance",
        flow.transient_time, current.energy,
        windows >= 2 ? fmt::format(" (change {:.2g}, outlets {:.2g})", flow.energy_change,
                                   flow.outlet_change)
                     : std::string(),
        flow.unconverged_steps, n));
    if (windows >= s.min_windows && flow.energy_change <= s.tolerance &&
        flow.outlet_change <= s.tolerance)
      return;
    previous = current;
    current = WindowMeans{};
    current.outflow.assign(outlets.size(), 0.0);
  }
  throw GasNotConverged(fmt::format(
      "the particle-free initial flow did not settle in gas.establish.max_time = {} s of time "
      "steps of {} s: settled needs at least {} windows of {} s whose means change by at most "
      "gas.establish.tolerance = {}; after {} windows the last changes were {:.3g} (kinetic "
      "energy) and {:.3g} (outlet flow / inflow)",
      s.max_time, s.dt, s.min_windows, s.window, s.tolerance, windows, flow.energy_change,
      flow.outlet_change));
}

}  // namespace

EstablishedFlow establish_flow(GasSolver& gas, const EstablishSettings& s,
                               const EstablishProgress& progress,
                               const BetweenSteps& between_steps) {
  EstablishedFlow flow;
  flow.steady = iterate_until_stalled(gas, s, flow, progress, between_steps);
  if (!flow.steady) {
    step_until_settled(gas, s, flow, progress, between_steps);
    gas.restart_clock();
  }
  flow.kinetic_energy = gas.kinetic_energy();
  for (std::size_t n = 0; n < gas.boundaries().patches.size(); ++n) {
    const Patch& p = gas.boundaries().patches[n];
    if (p.kind == PatchKind::outlet) flow.outlets.push_back({p.name, gas.patch_flow_parts(n)});
  }
  return flow;
}

std::vector<std::string> describe_outlets(const EstablishedFlow& flow) {
  std::vector<std::string> lines;
  for (const auto& o : flow.outlets) {
    const PatchFlowParts& q = o.parts;
    lines.push_back(
        fmt::format("{}: {:.4g} m^3/s out, {:.4g} m^3/s back in over {:.0f} % of its area", o.name,
                    q.outflow, q.backflow, 100.0 * q.backflow_area / std::max(q.area, 1e-300)));
  }
  return lines;
}

}  // namespace pollen::gas
