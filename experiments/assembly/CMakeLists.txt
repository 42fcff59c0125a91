# Planners from config: the planner registry, guided diffusion planners, the shared planning
# context, refined planners.
g2dp_library(experiments_assembly DEPS g2dp_diffusion g2dp_refine g2dp_evaluation g2dp_occupancy)
