find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# pollen_test(<name> LABEL <labels> SOURCES <files...>): one GoogleTest executable per area
# file group; every test carries the CTest label of its area so `ctest -L dem` runs one area,
# and the long ones (minutes in a release build) also `long`, which the sanitizer test presets
# leave out (CMakePresets.json).
function(pollen_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "LABEL;SOURCES" ${ARGN})
  if("long" IN_LIST T_LABEL AND NOT POLLEN_LONG_TESTS)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE pollen_core fmt::fmt GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  pollen_warnings(${name})
  target_compile_definitions(${name} PRIVATE
    POLLEN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    POLLEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} TEST_LIST ${name}_TESTS PROPERTIES TIMEOUT ${T_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
  # The labels are set by a script CTest reads after the discovered tests: the discovery
  # script writes its PROPERTIES unquoted, which would split a list of labels ("dem;long").
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_file}" "if(DEFINED ${name}_TESTS)\n"
       "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABEL}\")\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
endfunction()

pollen_test(test_dem_unit LABEL dem SOURCES
  unit/test_linear_spring_dashpot.cpp
  unit/test_records.cpp
  unit/test_radix_sort.cpp
  unit/test_neighbour_search.cpp
  unit/test_history.cpp
  unit/test_blow_up.cpp)
pollen_test(test_dem_verification LABEL dem SOURCES
  verification/test_normal_impact.cpp
  verification/test_chung_ooi.cpp
  verification/test_thread_determinism.cpp)
# Contact mechanisms beyond the spring-dashpot law, each off by default (docs/dem.md): rolling
# resistance and cohesion. Also `coupling`: their coarse-grained parcels are checked too.
pollen_test(test_contact_mechanisms LABEL dem coupling SOURCES
  verification/test_rolling_resistance.cpp
  verification/test_adhesion.cpp)
# Long runs (1e9 particle-steps and a settling bed) in their own executable.
pollen_test(test_dem_long LABEL dem long SOURCES verification/test_energy_and_settling.cpp)
pollen_test(test_case_file LABEL io SOURCES unit/test_case_file.cpp)
pollen_test(test_case_text LABEL io SOURCES unit/test_case_text.cpp)
pollen_test(test_state_files LABEL io SOURCES unit/test_state_files.cpp)
pollen_test(test_output_file LABEL io SOURCES unit/test_output_file.cpp
  unit/test_stop_request.cpp)
pollen_test(test_restart LABEL io SOURCES verification/test_restart.cpp)
pollen_test(test_measure LABEL io SOURCES verification/test_measure.cpp)
pollen_test(test_gas_boundaries LABEL gas SOURCES unit/test_gas_boundaries.cpp)
pollen_test(test_gas_sor LABEL gas SOURCES unit/test_red_black_sor.cpp)
pollen_test(test_gas_verification LABEL gas SOURCES
  verification/test_gas_turbulence.cpp
  verification/test_gas_graded.cpp
  verification/test_gas_steps.cpp)
# The converged flows (cavity at 128 x 128, duct, the paper box, the graded channels).
pollen_test(test_gas_long LABEL gas long SOURCES
  verification/test_gas_channel_graded.cpp
  verification/test_gas_cavity.cpp
  verification/test_gas_duct.cpp
  verification/test_gas_box.cpp)
pollen_test(test_coupling_drag LABEL coupling SOURCES unit/test_drag.cpp)
pollen_test(test_coupling LABEL coupling SOURCES verification/test_coupling.cpp
  verification/test_near_wall.cpp
  verification/test_packed_bed.cpp
  verification/test_coarse_grain.cpp)
# The fluidised beds (about 1e8 particle-steps) and the reduced paper cases.
pollen_test(test_coupling_long LABEL coupling long SOURCES verification/test_fluidised_bed.cpp
  verification/test_coupled_cases.cpp)
# HDF5 + XDMF output; the test reads the file back through the HDF5 C API itself. Also the
# output of graded grids (node coordinates, the XDMF RectMesh, the plane maps' graded bins).
pollen_test(test_output LABEL io SOURCES verification/test_output.cpp
  verification/test_output_resume.cpp
  verification/test_output_graded.cpp)
target_link_libraries(test_output PRIVATE HDF5::HDF5)

# `pollen run --restart` end to end: the continued run's outputs equal the uninterrupted run's.
add_test(NAME RestartCli.ContinuesBitForBit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(RestartCli.ContinuesBitForBit PROPERTIES LABELS "io;long" TIMEOUT 600)
# The near-wall coupling switches on: bitwise for 1 and 2 threads and across a restart.
add_test(NAME NearWallCli.SwitchesOnAreBitwiseForThreadsAndRestart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/near_wall_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(NearWallCli.SwitchesOnAreBitwiseForThreadsAndRestart
                     PROPERTIES LABELS "coupling;runs" TIMEOUT 900)
# How a run ends when asked to or when it cannot write (README "Exit codes"), and that a
# kill at any moment loses nothing (docs/output.md): on the small case of
# small_coupled_case.sh, each continued run compared with an uninterrupted one.
add_test(NAME RunEndings.StopSignalsWriteACheckpoint
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stop_signals_cli.sh $<TARGET_FILE:pollen>)
add_test(NAME RunEndings.OutputErrorsKeepThePreviousCheckpoint
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_errors_cli.sh $<TARGET_FILE:pollen>)
add_test(NAME RunEndings.KilledRunsContinueBitForBit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_restart_cli.sh $<TARGET_FILE:pollen>)
add_test(NAME RunEndings.ReaderHoldingRunH5DoesNotStopTheRun
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/h5_reader_cli.sh $<TARGET_FILE:pollen>)
# Label runs: scripts of many whole runs of the pollen binary, seconds each in a release build
# and 20 to 30 times that under the sanitizers, whose presets leave them out: the code they
# drive is in the sanitizers' suites through the unit tests (the parallel kernels; the output
# files' error paths: Hdf5Output.*, Restart.InterruptedWriteLeavesThePreviousCheckpoint,
# OutputFile.*).
set_tests_properties(RunEndings.OutputErrorsKeepThePreviousCheckpoint
                     RunEndings.ReaderHoldingRunH5DoesNotStopTheRun
                     PROPERTIES LABELS "io;runs" TIMEOUT 900)
set_tests_properties(RunEndings.StopSignalsWriteACheckpoint RunEndings.KilledRunsContinueBitForBit
                     PROPERTIES LABELS "io;long" TIMEOUT 900)
# scripts/make_figures.py on a small real run: every figure written, a valid PNG of sensible
# size, referenced by report.md (docs/figures.md); needs /usr/bin/python3 with matplotlib, h5py.
add_test(NAME Figures.ToolWritesEveryFigure
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.sh $<TARGET_FILE:pollen>)
set_tests_properties(Figures.ToolWritesEveryFigure PROPERTIES LABELS "io;long" TIMEOUT 900)

# coupling.initial_gas = "from_run": a coupled run starts from a gas-only run's saved flow.
add_test(NAME GasStateCli.StartsFromAnEarlierRun
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gas_state_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(GasStateCli.StartsFromAnEarlierRun PROPERTIES
                     LABELS "coupling;long" TIMEOUT 600)

# The include floors of docs/architecture.md, read from that page: the tree follows them, and
# the checker finds exactly the violations planted in tests/architecture/fixture/.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Architecture.IncludesFollowTheFloors
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py
                 --root ${PROJECT_SOURCE_DIR})
add_test(NAME Architecture.FixtureViolationsAreFound
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py
                 --root ${CMAKE_CURRENT_SOURCE_DIR}/architecture/fixture
                 --table ${PROJECT_SOURCE_DIR}/docs/architecture.md
                 --expect ${CMAKE_CURRENT_SOURCE_DIR}/architecture/fixture_violations.txt)
set_tests_properties(Architecture.IncludesFollowTheFloors Architecture.FixtureViolationsAreFound
                     PROPERTIES LABELS architecture TIMEOUT 60)

# A gas-only run out of iterations: summary.json says "not converged" (not "failed").
add_test(NAME GasCli.NotConvergedSummary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gas_not_converged_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(GasCli.NotConvergedSummary PROPERTIES LABELS io TIMEOUT 300)

# `pollen check`: physically inconsistent cases refused naming the key, a misspelt key named as
# the typo, the warning for contacts of few steps.
add_test(NAME CheckCli.RefusesInconsistentCases
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(CheckCli.RefusesInconsistentCases PROPERTIES LABELS io TIMEOUT 120)

# Every case file in cases/ passes `pollen check` and runs a few steps (about a minute).
add_test(NAME Cases.EveryShippedCaseStarts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cases_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(Cases.EveryShippedCaseStarts PROPERTIES LABELS "cases;long" TIMEOUT 900)

# The fuzz corpus and every input a campaign found, replayed through the case check
# (tests/fuzz, docs/fuzzing.md): each passes or is refused with a CaseError.
add_subdirectory(fuzz)

# Blow-up detection: a case per trigger stops with exit code 3, its message, summary.json
# "failed", failed_state.h5 (read with h5dump) and the last periodic checkpoint kept.
add_test(NAME BlowUpCli.DemTriggers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blow_up_cli.sh $<TARGET_FILE:pollen> dem)
add_test(NAME BlowUpCli.CoupledTriggers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blow_up_cli.sh $<TARGET_FILE:pollen> coupling)
set_tests_properties(BlowUpCli.DemTriggers PROPERTIES LABELS dem TIMEOUT 300)
# The coupled triggers run the demo's 52,201 parcels: 20 s in a release build, over 5 minutes
# under ASan, so long (the release suite runs it).
set_tests_properties(BlowUpCli.CoupledTriggers PROPERTIES LABELS "coupling;long" TIMEOUT 300)

# The ThreadSanitizer build only: a planted race in a parallel loop is reported and fails.
if(POLLEN_SANITIZE STREQUAL "thread")
  add_executable(tsan_race_canary sanitizer/tsan_race_canary.cpp)
  target_link_libraries(tsan_race_canary PRIVATE TBB::tbb)
  target_include_directories(tsan_race_canary PRIVATE ${PROJECT_SOURCE_DIR})
  pollen_warnings(tsan_race_canary)
  add_test(NAME Tsan.RaceInAParallelLoopFailsTheRun
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/tsan_canary.sh
                   $<TARGET_FILE:tsan_race_canary>)
  set_tests_properties(Tsan.RaceInAParallelLoopFailsTheRun PROPERTIES LABELS tsan TIMEOUT 60)
endif()

# `pollen --version` and the build recorded in summary.json.
add_test(NAME VersionCli.NamesTheBuild
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/version_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(VersionCli.NamesTheBuild PROPERTIES LABELS io TIMEOUT 120)

# pollen sweep (docs/sweeps.md): the sweep file, the variants and the table in-process, and a
# four-variant sweep whole, killed and completed, with its refusals.
pollen_test(test_sweep LABEL sweep SOURCES unit/test_sweep.cpp)
target_link_libraries(test_sweep PRIVATE pollen_sweep)
add_test(NAME SweepCli.KilledSweepCompletesWithTheSameResults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(SweepCli.KilledSweepCompletesWithTheSameResults
                     PROPERTIES LABELS "sweep;runs" TIMEOUT 600)
# pollen sweep --slurm against a real one-node Slurm on localhost (tests/slurm/cluster.sh;
# Debian's slurm-wlm and munge, which scripts/setup.sh installs).
add_test(NAME SlurmCli.ArrayGivesTheSameResults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cli.sh $<TARGET_FILE:pollen>)
set_tests_properties(SlurmCli.ArrayGivesTheSameResults
                     PROPERTIES LABELS "sweep;runs" TIMEOUT 600)

