#pragma once
#include <CLI/CLI.hpp>

#include "src/io/case_file.hpp"

namespace pollen {
/// Adds `pollen run CASE.toml` and `pollen check CASE.toml`.
void add_run_commands(CLI::App& app);
}  // namespace pollen
