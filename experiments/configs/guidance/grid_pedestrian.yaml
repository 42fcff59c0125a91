# grid_pedestrian: the `grid` planner with the worked-example term of docs/extending.md added,
# pedestrian_clearance (guidance/terms/pedestrian_clearance.cc): a squared hinge on the clearance
# to pedestrians and cyclists (their constant-velocity futures) below 1.5 m. Being a file of this
# folder makes it a planner: `g2dp simulate --planner grid_pedestrian`. Not tuned: an example of
# extending the toolkit from YAML, not a shipped default.
model: g2dp
occupancy: unet
occupancy_options:
  unet: {checkpoint: checkpoints/occupancy_unet}
cost_volume: {gamma: 0.6}  # the grid planner's defaults (grid.yaml)
guidance:
  strategy: weighted_sum
  scale: 2.5
  window: [7, 8]
  injection: x0_straight_through
  inner_steps: 1
  terms:
    - {name: grid, weight: 1.0, options: {aggregation: topk, k: 10}}
    - {name: pedestrian_clearance, weight: 0.5, options: {margin: 1.5, neighbours: predicted}}
