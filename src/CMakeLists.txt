# Reading and checking a case (`pollen check`, src/run/check_case.hpp) and what it calls: its
# own library, so that the fuzz build (POLLEN_FUZZ, tests/fuzz) compiles and instruments this
# code alone. Only io/case_file.cpp includes toml++: through Debian's shared library here, from
# its headers alone in the fuzz build, so that the parser is instrumented too.
add_library(pollen_case STATIC
  util/input_file.cpp
  util/output_file.cpp
  io/case_file.cpp
  io/toml_characters.cpp
  io/dem_case.cpp
  io/gas_case.cpp
  gas/graded_axis.cpp
  io/boundaries_case.cpp
  io/probes_case.cpp
  io/coupled_case.cpp
  io/output_case.cpp
  io/initial_gas_run.cpp
  io/result_extras_case.cpp
  io/sweep_file.cpp
  gas/boundaries.cpp
  coupling/coupling_interval.cpp
  gas/gas_checkpoint.cpp
  gas/gas_state_file.cpp
  run/check_case.cpp
)
# TBB: the DEM and gas headers the readers include hold inline code that calls it.
target_link_libraries(pollen_case PUBLIC pollen_kernels TBB::tbb PRIVATE fmt::fmt)
if(POLLEN_FUZZ)
  target_include_directories(pollen_case SYSTEM PRIVATE
    $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(pollen_case PRIVATE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(pollen_case PRIVATE tomlplusplus::tomlplusplus)
endif()
pollen_warnings(pollen_case)
if(POLLEN_FUZZ)
  return()  # the fuzz build: nothing but pollen_case and the harness
endif()

add_library(pollen_core STATIC
  particles/particle_store.cpp
  particles/radix_sort.cpp
  particles/cell_list.cpp
  dem/neighbour_list.cpp
  dem/contact_pass.cpp
  dem/integrate_pass.cpp
  dem/dem_system.cpp
  dem/blow_up.cpp
  dem/energy.cpp
  dem/workloads.cpp
  dem/layer_generator.cpp
  io/lammps_data.cpp
  gas/probes.cpp
  gas/pressure_solver.cpp
  gas/gas_solver.cpp
  gas/gas_settings.cpp
  gas/gas_boundary_values.cpp
  gas/gas_momentum.cpp
  gas/gas_pressure_correction.cpp
  gas/gas_advance.cpp
  gas/k_epsilon.cpp
  gas/line_sor.cpp
  util/write_text.cpp
  coupling/particle_deposit.cpp
  coupling/coupled_system.cpp
  coupling/coupled_near_wall.cpp
  coupling/wall_law_factors.cpp
  coupling/diffusion_smoothing.cpp
  coupling/turbulent_dispersion.cpp
  coupling/checkpoint.cpp
  output/planes.cpp
  output/run_output.cpp
  dem/dem_checkpoint.cpp
  dem/dem_checkpoint_file.cpp
  gas/establish_flow.cpp
  particles/state_hash.cpp
  util/peak_rss.cpp
  measure/laser_absorbance.cpp
  measure/piv_projection.cpp
  measure/piv_image.cpp
  measure/piv_correlation.cpp
  measure/piv_comparison.cpp
  output/particle_selection.cpp
  output/xdmf.cpp
  output/hdf5_objects.cpp
  output/hdf5_output.cpp
  output/failed_state.cpp
  run/log.cpp
  run/progress_line.cpp
  run/runout_table.cpp
  run/summary_json.cpp
  run/particle_csv.cpp
  run/probe_files.cpp
  run/dem_run.cpp
  run/gas_run.cpp
  run/coupled_run.cpp
  run/initial_gas.cpp
  run/stop_request.cpp
  run/run_case.cpp
  run/bench_dem.cpp
  run/result_extras.cpp
  util/build_info.cpp
)
target_link_libraries(pollen_core
  PUBLIC pollen_case pollen_kernels TBB::tbb
  PRIVATE fmt::fmt Eigen3::Eigen  # Eigen: the FFT of measure/piv_correlation.cpp only
  HDF5::HDF5)  # output/hdf5_output.cpp only; no HDF5 type appears in a header
pollen_warnings(pollen_core)

# What built the binary (src/util/build_info.hpp): the options at configure time, the git
# commit and uncommitted changes at every build (cmake/git_state.cmake).
set(pollen_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
if(POLLEN_SIMD STREQUAL "portable" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(POLLEN_SIMD_TARGET "portable (-march=x86-64-v3)")
elseif(POLLEN_SIMD STREQUAL "native")
  set(POLLEN_SIMD_TARGET "native (-march=native)")
else()
  set(POLLEN_SIMD_TARGET "${POLLEN_SIMD} (the compiler's default)")
endif()
file(CONFIGURE OUTPUT ${pollen_generated}/pollen_build_options.hpp CONTENT
     "// Written by src/CMakeLists.txt at configure time.
#define POLLEN_VERSION \"${PROJECT_VERSION}\"
#define POLLEN_COMPILER \"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\"
#define POLLEN_BUILD_TYPE \"${CMAKE_BUILD_TYPE}\"
#define POLLEN_SIMD_TARGET \"${POLLEN_SIMD_TARGET}\"
#define POLLEN_SANITIZERS \"${POLLEN_SANITIZE}\"
")
add_custom_target(pollen_git_state
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DGIT_STATE_OUT=${pollen_generated}/pollen_git_state.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_state.cmake
  BYPRODUCTS ${pollen_generated}/pollen_git_state.hpp
  COMMENT "pollen: the git commit of the tree")
add_dependencies(pollen_core pollen_git_state)
target_include_directories(pollen_core PRIVATE ${pollen_generated})

# Sweeps of runs (docs/sweeps.md): the variants as processes of the pollen binary, their table,
# Slurm job arrays.
add_library(pollen_sweep STATIC
  sweep/variants.cpp
  sweep/child_process.cpp
  sweep/variant_state.cpp
  sweep/results_table.cpp
  sweep/slurm.cpp
  sweep/sweep_run.cpp
)
target_link_libraries(pollen_sweep PUBLIC pollen_core PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(pollen_sweep PRIVATE ${pollen_generated})
pollen_warnings(pollen_sweep)

add_executable(pollen
  cli/main.cpp
  cli/bench_dem_command.cpp
  cli/run_command.cpp
  cli/sweep_command.cpp
)
target_link_libraries(pollen PRIVATE pollen_sweep pollen_core CLI11::CLI11 fmt::fmt)
pollen_warnings(pollen)
# The command sits at the top of the build folder: build/release/pollen.
set_target_properties(pollen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
