cmake_minimum_required(VERSION 3.20)
project(g2dp VERSION 0.1.0 LANGUAGES CXX)

# g2dp: grid-guided diffusion motion planning toolkit. One library per folder, one executable.
# Dependency direction (no folder includes a folder to its right):
#   core <- scenarios, occupancy, evaluation <- guidance <- diffusion, refine <- experiments

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(G2DP_SANITIZE "Debug build with address and undefined-behaviour sanitizers" OFF)
option(G2DP_BUILD_TESTS "Build the test suite" ON)
option(G2DP_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra)
if(G2DP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(G2dpDependencies)

# The git revision and build type are recorded in every result file. The revision header is
# regenerated at every build (cmake/GitRevision.cmake), not frozen at configure time.
set(G2DP_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(g2dp_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUTPUT=${G2DP_GENERATED_DIR}/g2dp_git_revision.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${G2DP_GENERATED_DIR}/g2dp_git_revision.h
  COMMENT "git revision")

# g2dp_library(name DEPS ...): the folder's *.cc files as library g2dp_<name>, linked PUBLIC to
# DEPS. A folder without sources yet becomes an INTERFACE library with the same dependencies.
function(g2dp_library name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  list(FILTER sources EXCLUDE REGEX ".*/main\\.cc$")
  if(sources)
    add_library(g2dp_${name} STATIC ${sources})
    target_include_directories(g2dp_${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(g2dp_${name} PUBLIC ${ARG_DEPS})
  else()
    add_library(g2dp_${name} INTERFACE)
    target_include_directories(g2dp_${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(g2dp_${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(scenarios)
add_subdirectory(evaluation)
add_subdirectory(occupancy)
add_subdirectory(guidance)
add_subdirectory(diffusion)
add_subdirectory(refine)
add_subdirectory(experiments)

if(G2DP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
