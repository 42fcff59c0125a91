# One test executable per folder: tests/<folder>/*.cc (tests and their helpers) -> g2dp_<folder>_tests.
# tests/testing/ holds header-only helpers any of them may include.
include(GoogleTest)
# Recorded driving data lives beside the checkout (../shared/data); a clone made elsewhere from a
# local checkout (git clone . /tmp/x/fresh) reads the data beside that origin instead.
set(g2dp_data_guess "${PROJECT_SOURCE_DIR}/../shared/data")
if(NOT EXISTS "${g2dp_data_guess}")
  execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" config --get remote.origin.url
                  OUTPUT_VARIABLE g2dp_origin OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(g2dp_origin AND EXISTS "${g2dp_origin}/../shared/data")
    get_filename_component(g2dp_data_guess "${g2dp_origin}/../shared/data" ABSOLUTE)
  endif()
endif()
set(G2DP_SHARED_DATA_DIR "${g2dp_data_guess}" CACHE PATH
    "Recorded driving data (read in place, never copied)")
if(NOT EXISTS "${G2DP_SHARED_DATA_DIR}")
  message(WARNING "G2DP_SHARED_DATA_DIR=${G2DP_SHARED_DATA_DIR} does not exist: the importer "
                  "tests that read recorded data will fail; pass -DG2DP_SHARED_DATA_DIR=<path>")
endif()

# Test properties: one BLAS thread; under the sanitizers every UBSan finding aborts the test
# (UBSan only prints by default, which a passing test would hide). ENVIRONMENT_MODIFICATION
# (CMake >= 3.22) because gtest_discover_tests splits a two-entry ENVIRONMENT list.
set(G2DP_TEST_PROPERTIES TIMEOUT 600 ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
if(G2DP_SANITIZE)
  list(APPEND G2DP_TEST_PROPERTIES ENVIRONMENT_MODIFICATION
       "UBSAN_OPTIONS=set:halt_on_error=1:print_stacktrace=1")
endif()

function(g2dp_tests folder)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  if(NOT test_sources)
    return()
  endif()
  add_executable(g2dp_${folder}_tests ${test_sources})
  target_link_libraries(g2dp_${folder}_tests PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
  target_include_directories(g2dp_${folder}_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(g2dp_${folder}_tests PRIVATE
      G2DP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" G2DP_SHARED_DATA_DIR="${G2DP_SHARED_DATA_DIR}")
  gtest_discover_tests(g2dp_${folder}_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 120
                       PROPERTIES ${G2DP_TEST_PROPERTIES})
endfunction()

# The hand-made TAF-BW-layout fixture of the importer tests, written at build time from its script
# (its files are named like a recording's, so they are generated, not committed).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(G2DP_TAF_FIXTURE ${CMAKE_CURRENT_BINARY_DIR}/fixtures/taf_signals)
set(G2DP_TAF_FIXTURE_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/data/taf_signals/make_fixture.py)
add_custom_command(
  OUTPUT ${G2DP_TAF_FIXTURE}/recorded_trackfiles/rec/vehicle_tracks_000.csv
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${G2DP_TAF_FIXTURE}
  COMMAND Python3::Interpreter ${G2DP_TAF_FIXTURE_SCRIPT} ${G2DP_TAF_FIXTURE}
  DEPENDS ${G2DP_TAF_FIXTURE_SCRIPT}
  COMMENT "TAF-BW-layout test fixture")
add_custom_target(taf_signals_fixture
                  DEPENDS ${G2DP_TAF_FIXTURE}/recorded_trackfiles/rec/vehicle_tracks_000.csv)

g2dp_tests(core g2dp_core)
g2dp_tests(scenarios g2dp_scenarios g2dp_evaluation)
add_dependencies(g2dp_scenarios_tests taf_signals_fixture)
target_compile_definitions(g2dp_scenarios_tests PRIVATE G2DP_TAF_FIXTURE="${G2DP_TAF_FIXTURE}")
g2dp_tests(evaluation g2dp_evaluation g2dp_scenarios)
g2dp_tests(occupancy g2dp_occupancy g2dp_scenarios)
g2dp_tests(guidance g2dp_guidance g2dp_scenarios)
g2dp_tests(diffusion g2dp_diffusion g2dp_scenarios)
g2dp_tests(refine g2dp_refine g2dp_scenarios)
g2dp_tests(experiments g2dp_experiments_cli g2dp_experiments_assembly g2dp_experiments_sweep
           g2dp_experiments_viz g2dp_experiments_report)
add_dependencies(g2dp_experiments_tests g2dp)  # the kill-and-resume test runs the binary

# A one-node Slurm cluster on localhost runs a 2-shard experiment (tests/slurm). Skipped (77) when
# not root.
add_test(NAME SlurmClusterTest
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_cluster_test.sh $<TARGET_FILE:g2dp>)
set_tests_properties(SlurmClusterTest PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# notebooks_export/ executed and exported on small synthetic rows (tests/notebooks).
add_test(NAME NotebooksExportTest
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/notebooks/notebooks_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(NotebooksExportTest PROPERTIES TIMEOUT 600)

# tools/plot_deltas.py on small rows files (tests/tools).
add_test(NAME PlotDeltasTest
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_deltas_test.sh ${PROJECT_SOURCE_DIR})

# `g2dp reproduce --quick`: every experiment of experiments/ablations on one scenario, two variants
# (runs in the source tree, whose configs and checkpoints the experiments name; writes runs/quick).
add_test(NAME ReproduceQuickTest
         COMMAND bash -c "rm -rf runs/quick && \"$1\" reproduce --quick --threads 2" _
                 $<TARGET_FILE:g2dp>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ReproduceQuickTest PROPERTIES TIMEOUT 900 ENVIRONMENT "OPENBLAS_NUM_THREADS=1")

# Every experiment table in README.md and docs/ equals its committed rows' report (tests/docs).
add_test(NAME DocTablesTest
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/doc_tables_test.sh $<TARGET_FILE:g2dp>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
