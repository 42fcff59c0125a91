# Lambda (guidance.scale) of the shipped grid planner re-chosen on `tune` for the retrained
# denoiser: None against lambda 1, 2.5, 5 (the default) and 10 at the default window [7, 8], on
# the whole suite (168), NR and R. The choice rule: keep the default unless another lambda's paired
# delta to it excludes 0 (scale_window.yaml is the full scale x window grid). First run on every
# fourth scene (42) on 2026-12-18; that run pointed below 5 without an interval excluding 0, so it
# was repeated on the whole suite.
# Its grid rows were measured at the grid planner's defaults before grid_defaults.yaml and
# footprint_aggregation.yaml (lambda 5, gamma 0.95, top-15 footprint): pinned to what was run.
name: guidance_scale
description: grid guidance lambda on the whole tune suite, NR and R, retrained denoiser
suites: [tune]
modes: [nr, r]
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: lambda 1, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], cost_volume.gamma: 0.95, guidance.scale: 1.0}}
  - {label: lambda 2.5, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], cost_volume.gamma: 0.95, guidance.scale: 2.5}}
  - {label: lambda 5, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
  - {label: lambda 10, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], cost_volume.gamma: 0.95, guidance.scale: 10.0}}
