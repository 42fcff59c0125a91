# The paper's occupancy-weight curve: psi = gamma O + (1 - gamma) R for gamma in {0, ..., 1}, grid
# guidance at the shipped lambda 5 and window [7, 8], on the whole tuning suite, NR and R (the
# default gamma is chosen here). The choice rule, fixed before the run: keep the default 0.95
# unless another gamma's paired delta to it excludes 0 in one mode without a delta of the
# opposite sign excluding 0 in the other; deltas are shown against the default.
# Its grid rows were measured at the grid planner's defaults before grid_defaults.yaml and
# footprint_aggregation.yaml (lambda 5, gamma 0.95, top-15 footprint): pinned to what was run.
name: occupancy_gamma
description: grid guidance, gamma 0 .. 1, tune NR and R
suites: [tune]
modes: [nr, r]
baseline: gamma 0.95
variants:
  - {label: None, planner: unguided}
  - {label: gamma 0, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.0}}
  - {label: gamma 0.2, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.2}}
  - {label: gamma 0.4, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.4}}
  - {label: gamma 0.6, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.6}}
  - {label: gamma 0.8, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.8}}
  - {label: gamma 0.9, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.9}}
  - {label: gamma 0.95, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
  - {label: gamma 1.0, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 1.0}}
