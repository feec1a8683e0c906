#pragma once
// `pollen run` for a coupled CFD-DEM case (a case file with [grid] and [particles]).
#include <filesystem>

#include "src/io/case_file.hpp"

namespace pollen {
/// Runs the case to its t_end and writes into `out`: case_resolved.toml, runout.csv,
/// summary.json, log.txt, probes of the final gas state.
void run_coupled_case(CaseFile& file, const std::filesystem::path& out, int threads);
}  // namespace pollen
