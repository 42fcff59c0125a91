# One test executable per folder: tests/<folder>/*_test.cc -> g2dp_<folder>_tests.
include(GoogleTest)
set(G2DP_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Recorded driving data (read in place, never copied)")

# Test properties: one BLAS thread; under the sanitizers every UBSan finding aborts the test
# (UBSan only prints by default, which a passing test would hide). ENVIRONMENT_MODIFICATION
# (CMake >= 3.22) because gtest_discover_tests splits a two-entry ENVIRONMENT list.
set(G2DP_TEST_PROPERTIES TIMEOUT 600 ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
if(G2DP_SANITIZE)
  list(APPEND G2DP_TEST_PROPERTIES ENVIRONMENT_MODIFICATION
       "UBSAN_OPTIONS=set:halt_on_error=1:print_stacktrace=1")
endif()

function(g2dp_tests folder)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_util.cc)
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

g2dp_tests(core g2dp_core)
g2dp_tests(scenarios g2dp_scenarios g2dp_evaluation)
g2dp_tests(evaluation g2dp_evaluation g2dp_scenarios)
g2dp_tests(occupancy g2dp_occupancy g2dp_scenarios)
g2dp_tests(guidance g2dp_guidance g2dp_scenarios)
g2dp_tests(diffusion g2dp_diffusion g2dp_scenarios)
g2dp_tests(refine g2dp_refine g2dp_scenarios)
g2dp_tests(experiments g2dp_experiments)
