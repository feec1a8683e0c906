#pragma once
#include <CLI/CLI.hpp>

namespace pollen {
/// Adds `pollen bench dem`: runs a DEM workload and prints one JSON object of figures.
void add_bench_dem_command(CLI::App& bench);
}  // namespace pollen
