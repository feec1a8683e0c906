#include "src/gas/gas_state_file.hpp"

#include <fmt/format.h>

#include "src/util/atomic_binary_file.hpp"

namespace pollen::gas {

namespace {
constexpr char kMagic[] = "pollen gas state";
constexpr std::uint32_t kFormat = 1;
}  // namespace

std::string gas_state_key(const CaseFile& resolved, const GasSettings& settings) {
  return resolved.resolved_tables({"grid", "body", "walls", "patches", "gas"},
                                  {"gas.max_iterations", "gas.mode", "gas.verbosity", "gas.dt",
                                   "gas.end_time", "gas.output_interval", "gas.solver"}) +
         fmt::format("\ncentral_blend = {}\n", settings.central_blend);
}

std::filesystem::path gas_state_path(const std::filesystem::path& run_dir) {
  return run_dir / "gas_state.bin";
}

void write_gas_state(const std::filesystem::path& run_dir, const std::string& key,
                     const GasSolver& solver) {
  write_binary_atomically(gas_state_path(run_dir), [&](BinaryWriter& out) {
    out.text("magic", kMagic);
    out.value("format", kFormat);
    out.text("key", key);
    solver.save_state(out);
  });
}

void read_gas_state(const std::filesystem::path& run_dir, const std::string& key,
                    GasSolver& solver) {
  const auto path = gas_state_path(run_dir);
  auto f =
      open_binary(path, "coupling.initial_gas_run: no gas state (run the gas-only case first)");
  BinaryReader in(f.get(), path.string());
  if (in.text("magic") != kMagic) in.fail("not a pollen gas state");
  if (const auto v = in.value<std::uint32_t>("format"); v != kFormat)
    in.fail(fmt::format("format {} (this build reads {})", v, kFormat));
  if (in.text("key") != key)
    in.fail(
        "it holds the flow of a different case: [grid], [body], [walls], [patches] and the gas "
        "model must be the same as the gas-only run's (compare with its case_resolved.toml)");
  solver.load_state(in);
  in.finish();
}

}  // namespace pollen::gas
