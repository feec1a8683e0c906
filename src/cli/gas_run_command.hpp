#pragma once
// `pollen run` for a gas-only case (a case file with [grid] and no [particles]).
#include <filesystem>

#include "src/io/case_file.hpp"

namespace pollen {
/// Runs the gas case to a steady state or its end time and writes into `out`:
/// case_resolved.toml, probe_NAME.csv per probe line, summary.json.
void run_gas_case(CaseFile& file, const std::filesystem::path& out, int threads);
}  // namespace pollen
