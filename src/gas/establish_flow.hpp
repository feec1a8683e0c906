#pragma once
// The particle-free flow a coupled run starts in (coupling.initial_gas = "established";
// docs/coupling.md "Initial gas"). Steady SIMPLE iterations first; a flow without a steady
// state (an impinging jet in a closed box can oscillate) makes them stall, and then the flow is
// established by implicit time steps from where the iterations stopped until its statistics
// settle, and the run starts from the end state of those steps (not a time mean: a mean of
// an oscillating flow is no state the equations pass through).
//
// Stalled: the continuity residual has not fallen below 0.9 times its best value for
// `stall_iterations` iterations (a converging solve sets a new best every few iterations).
// Settled: the means over two successive windows of `window` seconds of the gas's kinetic
// energy and of each outlet's volume flow differ by at most `tolerance` (relative to the mean
// energy and to the inflow), after at least `min_windows` windows.
// Both phases report a line of progress at least every 30 s of wall time (a fine grid takes
// seconds per iteration), besides the line per window.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "src/gas/gas_solver.hpp"

namespace pollen::gas {

struct EstablishSettings {
  int max_iterations = 20000;   // steady SIMPLE iterations at most (gas.max_iterations)
  int stall_iterations = 2000;  // gas.establish.stall_iterations
  double dt = 1e-3;             // time step of the transient [s] (gas.establish.dt)
  double window = 0.1;          // averaging window [s] (gas.establish.window)
  double tolerance = 0.02;      // gas.establish.tolerance
  int min_windows = 3;          // the first window carries the start-up; two more compare
  double max_time = 5.0;        // transient time at most [s] (gas.establish.max_time)
};

/// An outlet's flow in the established state.
struct OutletFlow {
  std::string name;
  PatchFlowParts parts;
};

struct EstablishedFlow {
  bool steady = false;  // the steady iterations converged
  int iterations = 0;   // steady iterations taken
  std::int64_t transient_steps = 0;
  double transient_time = 0.0;  // [s]
  int unconverged_steps = 0;    // transient steps that ended at max_outer_iterations
  double energy_change = 0.0;   // relative change of the last two window means
  double outlet_change = 0.0;   // largest change of an outlet's window mean / inflow
  double kinetic_energy = 0.0;  // of the end state [J]
  std::vector<OutletFlow> outlets;
};

/// What the establishment reports while it goes: a line of text (the run logs it).
using EstablishProgress = std::function<void(const std::string&)>;

/// Called after every iteration and time step; may throw to abandon the solve (a stop request).
using BetweenSteps = std::function<void()>;

/// Brings `gas` (particle-free) to its established flow. Throws GasNotConverged if the
/// transient has not settled within max_time, naming the last changes.
EstablishedFlow establish_flow(
    GasSolver& gas, const EstablishSettings& settings, const EstablishProgress& progress,
    const BetweenSteps& between_steps = [] {});

/// Lines that describe the outlets' flow, backflow included (for the log).
std::vector<std::string> describe_outlets(const EstablishedFlow& flow);

}  // namespace pollen::gas
