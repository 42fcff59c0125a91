# The composition root: command-line subcommands, planner assembly from config, rendering, tables.
g2dp_library(experiments DEPS g2dp_diffusion g2dp_refine g2dp_scenarios g2dp_evaluation
             g2dp_occupancy opencv_core opencv_imgproc opencv_imgcodecs CLI11::CLI11)
add_executable(g2dp main.cc)
target_link_libraries(g2dp PRIVATE g2dp_experiments)
set_target_properties(g2dp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(G2DP_BUILD_BENCH)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cc)
  foreach(src ${bench_sources})
    get_filename_component(bench_name ${src} NAME_WE)
    add_executable(${bench_name} ${src})
    target_link_libraries(${bench_name} PRIVATE g2dp_experiments benchmark::benchmark)
    set_target_properties(${bench_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endforeach()
endif()
