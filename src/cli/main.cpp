// pollen: CFD-DEM solver for dilute particle-laden air flows.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "src/cli/bench_dem_command.hpp"
#include "src/cli/run_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pollen: CFD-DEM solver for dilute particle-laden air flows"};
  app.require_subcommand(1);
  auto* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  pollen::add_bench_dem_command(*bench);
  pollen::add_run_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const pollen::CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
