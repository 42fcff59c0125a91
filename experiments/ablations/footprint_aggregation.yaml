# The paper's footprint-aggregation table: mean, max and top-K (K = 5, 10, 15, 20) of the sampled
# footprint costs, grid guidance, on the tuning suite (the default K is chosen here).
name: footprint_aggregation
description: grid guidance, footprint aggregation, tune NR
suites: [tune]
modes: [nr]
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: mean, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: mean}}]}}
  - {label: max, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: max}}]}}
  - {label: top-5, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: topk, k: 5}}]}}
  - {label: top-10, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: topk, k: 10}}]}}
  - {label: top-15, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: topk, k: 15}}]}}
  - {label: top-20, planner: grid, overrides: {guidance.terms: [{name: grid, options: {aggregation: topk, k: 20}}]}}
