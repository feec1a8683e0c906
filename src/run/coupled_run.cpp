// The coupled run: start (the case, the folder, the system with its initial gas or the
// checkpoint, the outputs), then one advance() per DEM step, then finish() (probes,
// particles, summary). advance() holds only the named stages of a step, as incflo's
// Advance() does.
#include "src/run/coupled_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/coupling/checkpoint.hpp"
#include "src/coupling/coupled_system.hpp"
#include "src/dem/blow_up.hpp"
#include "src/dem/layer_generator.hpp"
#include "src/gas/establish_flow.hpp"
#include "src/gas/gas_state_file.hpp"
#include "src/io/coupled_case.hpp"
#include "src/io/initial_gas_run.hpp"
#include "src/output/failed_state.hpp"
#include "src/output/run_output.hpp"
#include "src/run/checkpoint_schedule.hpp"
#include "src/run/initial_gas.hpp"
#include "src/run/log.hpp"
#include "src/run/particle_csv.hpp"
#include "src/run/population_line.hpp"
#include "src/run/probe_files.hpp"
#include "src/run/progress_line.hpp"
#include "src/run/result_extras.hpp"
#include "src/run/run_errors.hpp"
#include "src/run/runout_table.hpp"
#include "src/run/stop_request.hpp"
#include "src/run/summary_json.hpp"
#include "src/util/host_name.hpp"
#include "src/util/input_file.hpp"
#include "src/util/output_file.hpp"
#include "src/util/peak_rss.hpp"
#include "src/util/write_text.hpp"

namespace pollen::run {

namespace {

using namespace coupling;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

CoupledCase read_case(CaseFile& file) {
  CoupledCase c = read_coupled_case(file);
  file.reject_unknown_keys();
  return c;
}

class CoupledRun {
 public:
  CoupledRun(CaseFile& file, const std::filesystem::path& out, int threads,
             const std::filesystem::path& restart_from,
             const std::filesystem::path& initial_gas_from);

  bool steps_left() const { return m_step <= m_steps; }
  void advance();
  void finish();
  [[noreturn]] void stop(int signal);

 private:
  // Start.
  void prepare_folder();
  std::unique_ptr<gas::GasSolver> initial_gas();
  void build_system();
  void describe();
  void count_steps();
  void open_outputs();
  // The stages of a step.
  void step_system();
  void write_snapshot_if_due();
  void note_gas_step();
  void write_row_and_checkpoint_if_due();
  void write_row();
  void write_checkpoint();
  void show_progress();
  // Failure: `action` with a blow-up (src/dem/blow_up.hpp) or a non-finite gas field in it
  // ends the run (fail()).
  template <class F>
  void guarded(F&& action) {
    try {
      action();
    } catch (const BlowUp& e) {
      fail(e.what());
    } catch (const gas::GasNotConverged& e) {
      fail(fmt::format("the gas step at DEM step {} (t = {:.6g} s) failed: {}",
                       m_sys->dem().steps(), m_sys->time(), e.what()));
    }
  }
  /// failed_state.h5, summary.json "failed", the outputs flushed, then RunFailure; the last
  /// periodic checkpoint stays as it was.
  [[noreturn]] void fail(const std::string& message);
  // Finish.
  void write_summary(const char* status, double wall, std::size_t rss_after_steps,
                     const std::string& message = {});

  CaseFile& m_file;
  const CoupledCase m_case;
  const std::filesystem::path m_out, m_restart_from;
  const std::filesystem::path m_initial_gas_from;  // --initial-gas: the established flow's folder
  const bool m_restart;
  const int m_threads;
  const std::string m_case_key;  // what a checkpoint must match: kKeysFreeAcrossRestart aside
  const double m_dt;

  std::unique_ptr<Log> m_log;
  std::unique_ptr<CoupledSystem> m_sys;
  RunCounters m_counters;
  CheckpointSchedule m_checkpoints;
  std::unique_ptr<output::RunOutput> m_h5;
  std::unique_ptr<RunoutTable> m_runout;
  std::unique_ptr<ProgressLine> m_progress;

  std::uint64_t m_n0 = 0;
  std::size_t m_rss_startup = 0;
  std::uint64_t m_steps = 0, m_rows_every = 1, m_first = 1, m_step = 1;
  bool m_gas_step = false;        // the step being taken starts a coupling interval
  double m_particle_steps = 0.0;  // this session's, for its rate
  double m_checkpoint_seconds = 0.0;
  int m_checkpoints_written = 0;
  std::uint64_t m_checkpoint_step = 0;  // the step of the newest checkpoint in the folder
};

CoupledRun::CoupledRun(CaseFile& file, const std::filesystem::path& out, int threads,
                       const std::filesystem::path& restart_from,
                       const std::filesystem::path& initial_gas_from)
    : m_file(file),
      m_case(read_case(file)),
      m_out(out),
      m_restart_from(restart_from),
      m_initial_gas_from(initial_gas_from),
      m_restart(!restart_from.empty()),
      m_threads(threads),
      m_case_key(file.resolved_toml_without(kKeysFreeAcrossRestart)),
      m_dt(m_case.dem.config.dt),
      m_checkpoints(m_case.checkpoint_interval, m_case.checkpoint_interval) {
  if (m_restart) check_checkpoint_case(m_restart_from, m_case_key);  // before anything is written
  prepare_folder();
  build_system();
  describe();
  count_steps();
  open_outputs();
  // From its first step on, a run has a checkpoint to continue from (docs/output.md).
  m_checkpoint_step = m_sys->dem().steps();
  if (!m_restart && m_case.checkpoint_interval > 0.0) write_checkpoint();
  m_first = m_step = m_sys->dem().steps() + 1;
  m_progress = std::make_unique<ProgressLine>();  // the rates count from here
}

// The population and the time steps, on the terminal and in log.txt.
void CoupledRun::describe() {
  const auto& c = m_case;
  m_n0 = m_sys->initial_particles();
  m_log->line("  {}", population_line(m_n0, c.dem.coarse_grain, c.dem.real_diameter));
  m_log->line(
      "  dt = {:.4g} s (Tsuji bound, paper Eq. 6: {:.4g} s); {} DEM steps per gas step "
      "(dt_gas = {:.4g} s); t_end = {} s",
      m_dt, c.dem.dt_tsuji, c.coupling.dem_steps_per_gas_step,
      c.coupling.dem_steps_per_gas_step * m_dt, c.dem.t_end);
  if (c.coupling.drag_reading == coupling::DragReading::eq5_as_printed)
    m_log->line(
        "  drag: paper Eq. 5 as printed, each particle the whole cell's beta dV (u - v); the "
        "gas keeps the cell's share, so the particles get n times the momentum it gives up "
        "(a reading, not physics: docs/coupling.md)");
  m_rss_startup = peak_rss_bytes();
}

// The run's last step and the steps between runout rows; a checkpoint past t_end is refused
// before any output is opened.
void CoupledRun::count_steps() {
  const auto& c = m_case;
  m_steps = static_cast<std::uint64_t>(std::llround(c.dem.t_end / m_dt));
  m_rows_every = static_cast<std::uint64_t>(std::max(1.0, std::round(c.runout_interval / m_dt)));
  if (m_sys->dem().steps() > m_steps)
    throw std::runtime_error(fmt::format(
        "the checkpoint is at t = {:.6g} s, past time.t_end = {} s: raise time.t_end to go on",
        m_sys->time(), c.dem.t_end));
}

void CoupledRun::prepare_folder() {
  make_directories(m_out);
  output::remove_failed_state(m_out);
  write_text(m_out / "case_resolved.toml", m_file.resolved_toml() + "\n");
  m_log = std::make_unique<Log>(m_out / "log.txt", m_restart);
  for (const auto& w : m_file.warnings()) m_log->line("warning: {}", w);
}

// The gas the particles start in: from the checkpoint (restart; loaded with the system),
// the converged particle-free flow solved now or read from an earlier run, or at rest.
std::unique_ptr<gas::GasSolver> CoupledRun::initial_gas() {
  const auto& c = m_case;
  if (!m_initial_gas_from.empty() && c.initial_gas != InitialGas::established)
    m_file.fail("coupling.initial_gas",
                "--initial-gas replaces the solve of the established flow: the case must have "
                "coupling.initial_gas = \"established\"");
  auto gas = std::make_unique<gas::GasSolver>(c.gas.grid, c.gas.settings, c.gas.boundaries);
  if (m_restart) {
    // The gas state comes from the checkpoint.
  } else if (c.initial_gas == InitialGas::established && !m_initial_gas_from.empty()) {
    // Solved once by --initial-gas-only for every case that establishes the same flow.
    try {
      gas::read_gas_state(m_initial_gas_from, established_gas_key(m_file, c), *gas);
    } catch (const InputFileError& e) {
      throw CaseError(std::string("--initial-gas: ") + e.what());
    }
    m_log->line("  initial gas: the established particle-free flow of {}",
                gas::gas_state_path(m_initial_gas_from).string());
  } else if (c.initial_gas == InitialGas::established) {
    establish_initial_gas(c, *gas, *m_log, m_out);
  } else if (c.initial_gas == InitialGas::from_run) {
    read_initial_gas_run(m_file, c, *gas);
    m_log->line("  initial gas: the particle-free flow of {}",
                gas::gas_state_path(c.initial_gas_run).string());
  } else {
    m_log->line("  initial gas: at rest");
  }
  return gas;
}

void CoupledRun::build_system() {
  const auto& c = m_case;
  ParticleStore particles;
  if (!m_restart) generate_layer(c.dem.layer, particles);
  const auto& g = c.gas.grid;
  m_log->line("pollen run {}: CFD-DEM, gas {} x {} x {} cells, {} threads", m_file.name(), g.nx(),
              g.ny(), g.nz(), m_threads);
  auto gas = initial_gas();
  m_sys = std::make_unique<CoupledSystem>(
      std::make_unique<DemSystem>(c.dem.config, std::move(particles)), std::move(gas), c.coupling);
  if (m_restart) {
    m_counters = read_checkpoint(m_restart_from, m_case_key, *m_sys);
    m_checkpoints = CheckpointSchedule(c.checkpoint_interval, m_counters.next_checkpoint);
    m_log->line("  restarted from {} at t = {:.6g} s (step {})",
                checkpoint_path(m_restart_from).string(), m_sys->time(), m_sys->dem().steps());
  }
  m_checkpoints.advance_past(m_sys->time(), m_dt);
}

// run.h5 (docs/output.md; a restarted run keeps what its checkpoint had seen of the earlier
// one and goes on writing it) and runout.csv, with its first row on a fresh start.
void CoupledRun::open_outputs() {
  const auto& c = m_case;
  const auto& names = m_sys->outlet_counts().names;
  const std::vector<std::string> outlets(names.begin(), names.end());
  if (c.output.hdf5 && m_restart) {
    const output::OutputProgress seen{m_counters.snapshots, m_counters.output_times_passed,
                                      m_counters.series_rows};
    m_h5 = std::make_unique<output::RunOutput>(m_out / "run.h5", m_file.resolved_toml(), outlets,
                                               c.output, c.dem.coarse_grain.alpha, c.dem.t_end,
                                               m_restart_from / "run.h5", seen);
  } else if (c.output.hdf5) {
    m_h5 = std::make_unique<output::RunOutput>(m_out / "run.h5", m_file.resolved_toml(), outlets,
                                               c.output, c.dem.coarse_grain.alpha, c.dem.t_end);
  }
  if (m_restart) {
    m_runout = std::make_unique<RunoutTable>(m_out, m_restart_from, m_counters.runout_bytes);
  } else {
    m_runout = std::make_unique<RunoutTable>(m_out, outlets);
    write_row();
    write_snapshot_if_due();  // output.times holding 0: the initial state
  }
}

// One DEM step of the run and what the run records of it.
void CoupledRun::advance() {
  step_system();
  write_snapshot_if_due();
  note_gas_step();
  write_row_and_checkpoint_if_due();
  show_progress();
  ++m_step;
}

void CoupledRun::step_system() {
  const auto n = static_cast<std::uint64_t>(m_case.coupling.dem_steps_per_gas_step);
  m_gas_step = m_sys->dem().steps() % n == 0;
  m_particle_steps += double(m_sys->dem().particles().size());
  guarded([&] { m_sys->step(); });
}

void CoupledRun::write_snapshot_if_due() {
  if (!m_h5) return;
  const auto due = m_h5->after_step(m_sys->time(), m_dt);
  if (!due.snapshot) return;
  const gas::GasSolver& gas = m_sys->gas();
  const gas::Field pressure = gas.static_pressure();
  m_h5->snapshot({.t = m_sys->time(),
                  .grid = gas.grid(),
                  .gas = gas.fields(),
                  .static_pressure = pressure,
                  .particles = m_sys->dem().particles()},
                 due.piv);
}

// A gas step that missed its tolerance is counted and logged (the run goes on).
void CoupledRun::note_gas_step() {
  if (!m_gas_step) return;
  const gas::StepReport& r = m_sys->last_gas_step();
  if (r.converged) return;
  ++m_counters.gas_steps_not_converged;
  m_log->file_only(
      fmt::format("gas step at t = {:.6f} s did not reach the tolerance in {} outer iterations "
                  "(continuity {:.2e})",
                  m_sys->time(), m_case.gas.settings.max_outer_iterations, r.residuals.continuity));
}

// Rows every output.runout_interval and after the last step; checkpoints by the schedule.
// The row of the last step comes after its checkpoint, so that a run extended from it writes
// the rows an uninterrupted run would.
void CoupledRun::write_row_and_checkpoint_if_due() {
  const bool last = m_step == m_steps;
  const bool regular_row = m_step % m_rows_every == 0;
  if (regular_row) write_row();
  if (m_checkpoints.due(m_sys->time(), m_dt, last)) write_checkpoint();
  if (last && !regular_row) write_row();
}

// A row of runout.csv and of run.h5's series.
void CoupledRun::write_row() {
  const OutletCounts& counts = m_sys->outlet_counts();
  const double r_out = 100.0 * double(counts.total()) / double(std::max<std::size_t>(m_n0, 1));
  m_runout->row(m_sys->time(), r_out, counts.counts, m_sys->inside());
  if (!m_h5) return;
  const auto contacts = m_sys->dem().contact_statistics();
  m_h5->series({.t = m_sys->time(),
                .r_out = r_out,
                .outlet_counts = counts.counts,
                .inside = m_sys->inside(),
                .particles = m_sys->dem().particles(),
                .pair_contacts = contacts.pair_contacts,
                .max_overlap_over_d = contacts.max_overlap_over_d});
}

void CoupledRun::write_checkpoint() {
  guarded([&] { m_sys->check_particle_count(true); });  // a checkpoint holds a scanned state
  const auto start = Clock::now();
  m_checkpoints.advance_past(m_sys->time(), m_dt);
  m_counters.next_checkpoint = m_checkpoints.next();
  m_counters.runout_bytes = m_runout->bytes();
  if (m_h5) {
    const output::OutputProgress p = m_h5->progress();
    m_counters.snapshots = p.snapshots;
    m_counters.output_times_passed = p.times_passed;
    m_counters.series_rows = p.series_rows;
  }
  coupling::write_checkpoint(m_out, m_case_key, *m_sys, m_counters);
  m_checkpoint_step = m_sys->dem().steps();
  m_checkpoint_seconds += seconds_since(start);
  ++m_checkpoints_written;
  m_log->file_only(
      fmt::format("checkpoint at t = {:.6f} s (step {})", m_sys->time(), m_sys->dem().steps()));
}

void CoupledRun::show_progress() {
  if (!m_progress->due(m_step == m_steps)) return;
  const double wall = m_progress->seconds();
  const double rate = double(m_step - m_first + 1) / wall;
  const double r_out = 100.0 * double(m_sys->outlet_counts().total()) / double(m_n0);
  const std::string text = fmt::format(
      "t = {:.4f} s  step {}/{}  {:.0f} steps/s  {:.3g} particle-steps/s  R_out {:.2f} %  "
      "inside {}  ETA {:.0f} s",
      m_sys->time(), m_step, m_steps, rate, m_particle_steps / wall, r_out, m_sys->inside(),
      ProgressLine::eta(m_steps - m_step, rate));
  m_progress->show(text);
  m_log->file_only(text);
}

void CoupledRun::finish() {
  guarded([&] { m_sys->check_particle_count(true); });
  m_progress->end();
  const double wall = m_progress->seconds();
  write_probe_files(m_out, m_sys->gas(), m_case.gas.probes);
  const std::size_t rss_after_steps = peak_rss_bytes();
  m_log->line("  peak memory: {:.3f} GB at start-up, {:.3f} GB after the steps ({:.0f} B/particle)",
              1e-9 * double(m_rss_startup), 1e-9 * double(rss_after_steps),
              double(rss_after_steps) / double(std::max<std::size_t>(m_n0, 1)));
  if (m_case.particles_csv)
    write_particle_csv(m_out / "particles_final.csv", m_sys->dem().particles());
  write_summary("finished", wall, rss_after_steps);
  const double r_out = 100.0 * double(m_sys->outlet_counts().total()) / double(m_n0);
  if (m_checkpoints_written > 0)
    m_log->line("  checkpoints: {} ({:.2f} s, {:.1f} % of the stepping)", m_checkpoints_written,
                m_checkpoint_seconds, 100.0 * m_checkpoint_seconds / std::max(wall, 1e-9));
  if (m_h5)
    m_log->line("  output: {} snapshots and the series in {} ({:.2f} s, {:.1f} % of the stepping)",
                m_h5->snapshots(), m_h5->path().filename().string(), m_h5->seconds(),
                100.0 * m_h5->seconds() / std::max(wall, 1e-9));
  m_log->line("R_out = {:.3f} % after {} s; {} gas steps did not reach the tolerance; wrote {}",
              r_out, m_sys->time(), m_counters.gas_steps_not_converged, m_out.string());
}

// Between steps: a checkpoint at this step (one off the schedule continues as well as any),
// the outputs published, summary.json "stopped".
void CoupledRun::stop(int signal) {
  m_progress->end();
  if (m_checkpoint_step != m_sys->dem().steps()) write_checkpoint();
  if (m_h5) m_h5->flush();
  write_summary("stopped", m_progress->seconds(), peak_rss_bytes());
  const std::string at = fmt::format(
      "at t = {:.6g} s (step {} of {}): checkpoint written; continue with --restart {} (the "
      "same case and --set)",
      m_sys->time(), m_sys->dem().steps(), m_steps, m_out.string());
  m_log->file_only(std::string("stopped by ") + signal_name(signal) + " " + at);
  throw_stopped(signal, at);
}

void CoupledRun::fail(const std::string& message) {
  m_progress->end();
  m_log->file_only("the run failed: " + message);
  const gas::GasSolver& gas = m_sys->gas();
  const gas::Field pressure = gas.static_pressure();
  const output::FailedGasView gas_view{gas.time(), gas.grid(), gas.fields(), pressure};
  const std::string failure = output::record_failed_state(
      m_out, m_file.resolved_toml(),
      {message, m_sys->dem().steps(), m_sys->time(), m_sys->dem().particles(), &gas_view});
  if (m_h5) m_h5->flush();  // runout.csv is flushed row by row
  write_summary("failed", m_progress->seconds(), peak_rss_bytes(), failure);
  throw RunFailure(failure);
}

void CoupledRun::write_summary(const char* status, double wall, std::size_t rss_after_steps,
                               const std::string& message) {
  const auto& c = m_case;
  const OutletCounts& counts = m_sys->outlet_counts();
  std::string per_outlet;
  for (std::size_t k = 0; k < counts.names.size(); ++k)
    per_outlet += fmt::format("{}\"{}\": {}", k ? ", " : "", counts.names[k], counts.counts[k]);
  const double r_out = 100.0 * double(counts.total()) / double(m_n0);
  const auto contacts = m_sys->dem().contact_statistics();
  SummaryJson results;
  results.add("parcels_initial", "{}", m_n0)
      .add("real_particles_initial", "{}", c.dem.coarse_grain.real_count(m_n0))
      .add("steps", "{}", m_sys->dem().steps())
      .add("t_end", "{:.9g}", m_sys->time())
      .add("R_out_final", "{:.6f}", r_out)
      .add("N_out", "{{{}}}", per_outlet)
      .add("N_inside", "{}", m_sys->inside())
      .add("gas_steps_not_converged", "{}", m_counters.gas_steps_not_converged)
      .add("pair_contacts", "{}", contacts.pair_contacts)
      .add("wall_contacts", "{}", contacts.wall_contacts)
      .add("max_overlap_over_d", "{:.6g}", contacts.max_overlap_over_d)
      .add("mean_overlap_over_d", "{:.6g}", contacts.mean_overlap_over_d);
  add_result_extras(results, m_sys->dem().particles(), c.dem.extras);
  add_contact_resolution(results, c.dem);
  SummaryJson parameters;
  parameters.add("dt", "{:.6g}", m_dt)
      .add("dt_tsuji", "{:.6g}", c.dem.dt_tsuji)
      .add("dem_steps_per_gas_step", "{}", c.coupling.dem_steps_per_gas_step)
      .add("threads", "{}", m_threads);
  SummaryJson timings;
  timings.add("wall_seconds", "{:.6g}", wall)
      .add("particle_steps_per_second", "{:.6g}", m_particle_steps / wall)
      .add("peak_rss_bytes", "{}", rss_after_steps)
      .add("dem_seconds", "{:.6g}", m_sys->dem_seconds())
      .add("coupling_seconds", "{:.6g}", m_sys->coupling_seconds())
      .add("output_seconds", "{:.6g}", m_h5 ? m_h5->seconds() : 0.0)
      .add("checkpoint_seconds", "{:.6g}", m_checkpoint_seconds)
      .add("snapshots", "{}", m_h5 ? m_h5->snapshots() : 0)
      .add("checkpoints", "{}", m_checkpoints_written)
      .text("host", host_name());
  run_summary(status, message, results, parameters, timings).write(m_out / "summary.json");
}

}  // namespace

void coupled_run(CaseFile& file, const std::filesystem::path& out, int threads,
                 const std::filesystem::path& restart_from,
                 const std::filesystem::path& initial_gas_from) {
  CoupledRun run(file, out, threads, restart_from, initial_gas_from);
  while (run.steps_left()) {
    if (const int signal = stop_signal()) run.stop(signal);
    run.advance();
  }
  run.finish();
}

}  // namespace pollen::run
