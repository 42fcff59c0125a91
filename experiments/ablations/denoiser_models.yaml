# The two shipped denoisers side by side, unguided and grid-guided, on `tune` (every fourth
# scene), NR and R: G2DP (2 s neighbour histories, checkpoints/denoiser_g2dp) against G2DP-dagger
# (current neighbour states only, checkpoints/denoiser_dagger), the paper's two models. The
# checkpoints' READMEs name their training runs; they differ in schedule as well as in inputs
# until both are trained by the same config.
# Its grid rows were measured at the grid planner's defaults before grid_defaults.yaml and
# footprint_aggregation.yaml (lambda 5, gamma 0.95, top-15 footprint): pinned to what was run.
name: denoiser_models
description: G2DP against G2DP-dagger, unguided and grid, tune NR and R
suites: [tune]
modes: [nr, r]
stride: 4
diagnostics: closed_loop
baseline: G2DP unguided
variants:
  - {label: G2DP unguided, planner: unguided}
  - {label: G2DP-dagger unguided, planner: unguided, overrides: {model: dagger}}
  - {label: G2DP grid, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
  - {label: G2DP-dagger grid, planner: grid_dagger, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
