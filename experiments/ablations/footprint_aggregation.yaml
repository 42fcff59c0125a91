# The paper's footprint-aggregation table: mean, max and top-K (K = 5, 10, 15, 20) of the sampled
# footprint costs, grid guidance at the shipped defaults (lambda and gamma as chosen by
# grid_defaults.yaml, window [7, 8]), on every second tuning scene (84), NR and R (the default
# aggregation is chosen here). The choice rule, fixed before the run:
# keep the default top-15 unless another aggregation's paired delta to it excludes 0 in one mode
# without a delta of the opposite sign excluding 0 in the other; deltas are against the default.
name: footprint_aggregation
description: grid guidance, footprint aggregation, tune NR and R
suites: [tune]
modes: [nr, r]
stride: 2
baseline: top-15
variants:
  - {label: None, planner: unguided}
  - {label: mean, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: mean}}]}}
  - {label: max, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: max}}]}}
  - {label: top-5, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: topk, k: 5}}]}}
  - {label: top-10, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: topk, k: 10}}]}}
  - {label: top-15, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: topk, k: 15}}]}}
  - {label: top-20, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: topk, k: 20}}]}}
