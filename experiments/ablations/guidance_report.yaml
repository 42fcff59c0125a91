# Issue 19's report: the shipped `grid` planner (its defaults as committed: U-Net occupancy,
# lambda 2.5, gamma 0.6, window [7, 8], top-10 footprint, prediction reused for 5 calls) against
# unguided on `hard`, NR and R, with paired intervals, and the grid planner of the defaults before
# (lambda 5, gamma 0.95, top-15). `hard` was used to choose none of them: lambda, gamma and K were
# chosen on `tune` (grid_defaults.yaml, footprint_aggregation.yaml), as were the others
# (guidance_mechanism.yaml, occupancy_refresh.yaml). None S=4 medoid (the medoid of 4 unguided
# samples) is samples.yaml's measurable gain on `tune` NR, reported here on a suite it was not
# found on.
name: guidance_report
description: the shipped grid planner against unguided, hard NR and R
suites: [hard]
modes: [nr, r]
diagnostics: closed_loop
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Grid, planner: grid}
  - {label: 'Grid (lambda 5, gamma 0.95, top-15)', planner: grid, overrides: {guidance.scale: 5.0, cost_volume.gamma: 0.95, guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}]}}
  - {label: None S=4 medoid, planner: unguided, overrides: {diffusion.num_samples: 4, diffusion.select: medoid}}
