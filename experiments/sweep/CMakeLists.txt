# Experiments: experiment files, their job lists and shards, the resumable parallel runner.
g2dp_library(experiments_sweep DEPS g2dp_experiments_assembly g2dp_experiments_report
             g2dp_scenarios g2dp_evaluation)
