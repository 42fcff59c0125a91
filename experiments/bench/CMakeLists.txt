# One Google Benchmark program per *_bench.cc, into <build>/bench/.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${bench_sources})
  get_filename_component(bench_name ${src} NAME_WE)
  add_executable(${bench_name} ${src})
  target_link_libraries(${bench_name} PRIVATE g2dp_experiments_assembly g2dp_scenarios
                        benchmark::benchmark)
  set_target_properties(${bench_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
# The grid energy's point-by-point reference evaluation lives with its test.
target_sources(guidance_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/guidance/grid_energy_reference.cc)
