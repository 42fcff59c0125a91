# The guided step, one factor against the plain lambda sigma^2 / alpha step of the shipped grid
# planner (its defaults as chosen by grid_defaults.yaml: one correction per guided step, no cap):
# lambda 2.5 split over 2 and 4 corrections (inner_steps with a smaller scale), and a cap on the largest position shift of one
# correction (guidance.max_shift_m, the clipping form of gradient normalisation) with lambda 10 and
# 20, so that the cap rather than lambda sets the step; and the normalised step (guidance.step_m:
# every correction moves the most-shifted pose by exactly 0.1 or 0.25 m, lambda unused). Every
# second tune scene (84), NR and R; deltas against the shipped step. The choice rule, fixed before the run: keep the plain step unless another's
# paired delta to it excludes 0 in one mode without a delta of the opposite sign excluding 0 in the
# other.
# Its grid rows were measured with the top-15 footprint, the default before
# footprint_aggregation.yaml: pinned to what was run.
name: guidance_step
description: grid guidance, the guided step (inner_steps, shift cap, normalised step), tune NR and R
suites: [tune]
modes: [nr, r]
stride: 2
baseline: plain step
variants:
  - {label: None, planner: unguided}
  - {label: plain step, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}]}}
  - {label: 2 x lambda 1.25, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 1.25, guidance.inner_steps: 2}}
  - {label: 4 x lambda 0.625, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 0.625, guidance.inner_steps: 4}}
  - {label: lambda 10 cap 0.5 m, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 10.0, guidance.max_shift_m: 0.5}}
  - {label: lambda 20 cap 0.5 m, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 20.0, guidance.max_shift_m: 0.5}}
  - {label: normalised 0.1 m, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.step_m: 0.1}}
  - {label: normalised 0.25 m, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.step_m: 0.25}}
