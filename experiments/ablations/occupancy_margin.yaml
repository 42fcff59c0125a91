# Issue 19's cost-field shape: with oracle occupancy psi is binary around agents, and at the
# shipped 0.5 m cells the grid energy's gradient is exactly zero until the plan's footprint
# already overlaps an occupied cell (tests/guidance/grid_energy_test.cc, "GradientReach..."): a
# reach of 0 m. A safety margin with a linear fall-off (cost_volume.margin m,
# occupancy/occupancy_margin.h: O' = max_c' (O(c') - d / margin)_+) gives it a reach of margin -
# 0.5 m. This file measures what that does at the grid planner's tuned defaults, U-Net and oracle
# occupancy, on the tuning suite, NR and R, with the open-loop diagnostics (overlap of the plan
# with the logged future before and after guidance). The rows of None, Grid (U-Net) and
# Grid (oracle), with their diagnostics, are predictor.yaml's (same scenarios, seed and planner
# files), copied under the same labels. The rule, fixed before the run: a margin becomes the
# grid planner's default only if its paired score delta against Grid (U-Net) excludes 0 upwards
# in one mode and downwards in neither; the committed grid tables are then rerun with it.
name: occupancy_margin
description: grid guidance with a 1 m / 2 m linear safety margin around occupancy, U-Net and oracle, tune NR and R
suites: [tune]
modes: [nr, r]
diagnostics: true
baseline: Grid (U-Net)
variants:
  - {label: None, planner: unguided}
  - {label: Grid (U-Net), planner: grid}
  - {label: Grid (U-Net) margin 1 m, planner: grid, overrides: {cost_volume.margin: 1.0}}
  - {label: Grid (U-Net) margin 2 m, planner: grid, overrides: {cost_volume.margin: 2.0}}
  - {label: Grid (oracle), planner: grid, overrides: {occupancy: oracle}}
  - {label: Grid (oracle) margin 2 m, planner: grid, overrides: {occupancy: oracle, cost_volume.margin: 2.0}}
