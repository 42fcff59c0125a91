# The cost of the U-Net occupancy prediction in closed loop: one prediction serves
# cost_volume.refresh_calls planning calls, reused in the later ego frames with its slices shifted
# by the elapsed time (occupancy/cost_volume_builder.h). refresh_calls 1 predicts every call (the
# paper); the deltas against it are the score cost of the reuse approximation, the median
# planner ms per call of each variant its latency (docs/occupancy.md, "Costs"). A stratified
# quarter of the tuning suite, NR.
# Its grid rows were measured at the grid planner's defaults before grid_defaults.yaml and
# footprint_aggregation.yaml (lambda 5, gamma 0.95, top-15 footprint): pinned to what was run.
name: occupancy_refresh
description: grid guidance, one U-Net prediction per 1 / 2 / 3 / 5 / 10 calls, tune (stride 4) NR
suites: [tune]
modes: [nr]
stride: 4
baseline: refresh 1
variants:
  - {label: None, planner: unguided}
  - {label: refresh 1, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1}}
  - {label: refresh 2, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 2}}
  - {label: refresh 3, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 3}}
  - {label: refresh 5, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 5}}
  - {label: refresh 10, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 10}}
