# The composition root, one library per job; dependencies point down this list (a library links
# only those above it):
#   report    result rows, tables, comparisons            (g2dp_experiments_report)
#   assembly  planners and their planning context from config (g2dp_experiments_assembly)
#   sweep     experiment files, shards, the resumable runner (g2dp_experiments_sweep)
#   viz       bird's-eye renders, OpenCV                  (g2dp_experiments_viz)
#   cli       the `g2dp` command line, CLI11              (g2dp_experiments_cli, executable g2dp)
#   bench     Google Benchmark programs
# configs/ holds the shipped planner, refiner and training files; ablations/ the experiment files.
add_subdirectory(report)
add_subdirectory(assembly)
add_subdirectory(sweep)
add_subdirectory(viz)
add_subdirectory(cli)

if(G2DP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
