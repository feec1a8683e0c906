#pragma once
// Checkpoints of a DEM-only run (`pollen run --restart DIR` on a case without [grid]):
// DIR/checkpoint.bin holds the resolved case file less time.t_end and the DEM's whole state
// (DemSystem::save_state), written atomically with a closing checksum like the coupled
// runs' (src/coupling/checkpoint.hpp).
#include <filesystem>
#include <string>

#include "src/dem/dem_system.hpp"

namespace pollen {

void write_dem_checkpoint(const std::filesystem::path& dir, const std::string& case_text,
                          const DemSystem& dem);
/// Throws unless dir holds a DEM checkpoint of this case (check before writing anything).
void check_dem_checkpoint_case(const std::filesystem::path& dir, const std::string& case_text);
void read_dem_checkpoint(const std::filesystem::path& dir, const std::string& case_text,
                         DemSystem& dem);

}  // namespace pollen
