#pragma once
// `pollen run` for a coupled CFD-DEM case (a case file with [grid] and [particles]).
#include <filesystem>

#include "src/io/case_file.hpp"

namespace pollen {
/// Runs the case to its t_end and writes into `out`: case_resolved.toml, runout.csv,
/// summary.json, log.txt, checkpoint.bin, probes of the final gas state. With `restart_from`
/// (a run folder), continues from its checkpoint instead of starting at t = 0.
void run_coupled_case(CaseFile& file, const std::filesystem::path& out, int threads,
                      const std::filesystem::path& restart_from = {});
}  // namespace pollen
