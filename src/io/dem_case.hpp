#pragma once
// Reading a DEM case (particles in the walled box, no gas) from a case file.
#include <string>

#include "src/dem/dem_system.hpp"
#include "src/dem/layer_generator.hpp"
#include "src/io/case_file.hpp"

namespace pollen {

struct DemCase {
  DemConfig config;
  LayerSpec layer;
  double t_end = 0.0;     // [s]
  double dt_tsuji = 0.0;  // paper Eq. 6 for the particle [s]
  double max_dt_over_tsuji = 1.0;
  std::string description;
};

/// Reads every DEM key (with defaults) and checks the time step against Eq. 6.
DemCase read_dem_case(CaseFile& file);

}  // namespace pollen
