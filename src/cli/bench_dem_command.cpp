#include "src/cli/bench_dem_command.hpp"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <memory>
#include <string>

#include "src/dem/workloads.hpp"
#include "src/io/lammps_data.hpp"
#include "src/util/peak_rss.hpp"
#include "src/util/state_hash.hpp"

namespace pollen {

namespace {
struct BenchDemOptions {
  std::string workload = "bed";
  std::size_t particles = 100000;
  std::uint64_t steps = 100;
  int threads = 0;
  double skin_diameters = -1.0;
  std::string export_lammps;
};

void run_bench_dem(const BenchDemOptions& o) {
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  Workload w = make_workload(parse_workload(o.workload), o.particles);
  if (o.skin_diameters >= 0.0) w.config.skin = o.skin_diameters * kPaperDiameter;
  if (!o.export_lammps.empty()) {
    write_lammps_data(o.export_lammps, w.particles, w.config.box,
                      fmt::format("workload {}, {} particles", o.workload, w.particles.size()));
  }
  const std::size_t n = w.particles.size();
  const auto t0 = std::chrono::steady_clock::now();
  DemSystem dem(w.config, std::move(w.particles));  // includes the first sort and list build
  for (std::uint64_t s = 0; s < o.steps; ++s) dem.step();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print(
      "{{\"workload\": \"{}\", \"particles\": {}, \"steps\": {}, \"threads\": {}, \"seconds\": "
      "{:.6g}, "
      "\"particle_steps_per_second\": {:.6g}, \"peak_rss_bytes\": {}, \"bytes_per_particle\": "
      "{:.1f}, "
      "\"contacts\": {}, \"neighbour_slots\": {}, \"rebuilds\": {}, \"skin\": {:.6g}, "
      "\"dt\": {:.6g}, \"state_hash\": \"{:016x}\"}}\n",
      o.workload, n, o.steps, threads, seconds, double(n) * double(o.steps) / seconds,
      peak_rss_bytes(), double(peak_rss_bytes()) / double(n), dem.pair_contacts(),
      dem.neighbours().slots(), dem.rebuilds(), dem.config().skin, dem.config().dt,
      state_hash(dem.particles()));
}
}  // namespace

void add_bench_dem_command(CLI::App& bench) {
  auto o = std::make_shared<BenchDemOptions>();
  auto* cmd = bench.add_subcommand("dem", "Time a DEM workload; prints one JSON object");
  cmd->add_option("--workload", o->workload, "bed | suspension")
      ->check(CLI::IsMember({"bed", "suspension"}));
  cmd->add_option("--particles", o->particles, "particle count (rounded to the lattice)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--steps", o->steps, "time steps to run");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)");
  cmd->add_option("--skin", o->skin_diameters,
                  "neighbour skin in particle diameters (default: the workload's)");
  cmd->add_option("--export-lammps", o->export_lammps,
                  "also write the initial state as a LAMMPS data file");
  cmd->callback([o] { run_bench_dem(*o); });
}

}  // namespace pollen
