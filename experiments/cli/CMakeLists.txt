# The g2dp command line: one file per command group, listed in commands.cc.
g2dp_library(experiments_cli DEPS g2dp_experiments_assembly g2dp_experiments_sweep g2dp_experiments_viz
             g2dp_experiments_report g2dp_scenarios g2dp_evaluation CLI11::CLI11)
add_executable(g2dp main.cc)
target_link_libraries(g2dp PRIVATE g2dp_experiments_cli)
set_target_properties(g2dp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
