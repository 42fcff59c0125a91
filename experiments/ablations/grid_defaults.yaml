# The grid planner's defaults after the two coordinate sweeps on `tune`: occupancy_gamma.yaml
# (at lambda 5) chose gamma 0.6 and guidance_scale.yaml (at gamma 0.95) chose lambda 2.5, each
# against the old default 0.95 / 5. This file checks the pair, which neither sweep ran: whole tune
# suite, NR and R, deltas against the old defaults. The rule, fixed before the run: ship the pair
# unless its paired delta to one of the two single changes excludes 0 downwards in a mode; then
# ship that single change. The rows of the four variants other than the pair are those of the two
# sweeps (same scenarios, seed and build arithmetic), copied under these labels.
# Its grid rows were measured with the top-15 footprint, the default before
# footprint_aggregation.yaml: pinned to what was run.
name: grid_defaults
description: lambda and gamma of the grid planner, singly and as a pair, tune NR and R
suites: [tune]
modes: [nr, r]
baseline: lambda 5 gamma 0.95
variants:
  - {label: None, planner: unguided}
  - {label: lambda 5 gamma 0.95, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
  - {label: lambda 2.5 gamma 0.95, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 2.5, cost_volume.gamma: 0.95}}
  - {label: lambda 5 gamma 0.6, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.6}}
  - {label: lambda 2.5 gamma 0.6, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 2.5, cost_volume.gamma: 0.6}}
