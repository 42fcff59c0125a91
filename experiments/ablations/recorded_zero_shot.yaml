# Zero-shot on recorded traffic (issue 21; docs/recorded_data.md): the baselines and the learned
# planner, trained on the procedural suites only, on the TAF-BW and NGSIM suites that
# `g2dp scenarios import --preset tafbw|ngsim` builds, NR and R, against IDM with paired
# intervals. "shared noise" is temporally consistent sampling (diffusion.noise: per_scenario),
# chosen on `tune` by temporal_consistency.yaml (the largest cut of the plan-to-plan change, no
# score difference there); these suites only report it. The diagnostics add the plan-to-plan
# change 1 s ahead of every variant (evaluation/plan_consistency.h). G2DP-dagger (current
# neighbour states only, checkpoints/denoiser_dagger) tests whether the recorded neighbours'
# histories are what the G2DP model fails on. The failure counts (scenes below 1 on each metric)
# are what docs/recorded_data.md's failure analysis reads.
# Its grid rows were measured at the grid planner's defaults before grid_defaults.yaml and
# footprint_aggregation.yaml (lambda 5, gamma 0.95, top-15 footprint): pinned to what was run.
# The rows of this file were measured before simulator.route_continuation became 200 m by
# default (2026-12-24, experiments/ablations/route_continuation.yaml): on the recorded suites the
# planners were shown the recorded route as it ends, which `simulator:` below pins. On the
# procedural suites the setting changes nothing.
name: recorded_zero_shot
description: baselines, G2DP and G2DP-dagger (per-call and shared noise, unguided and grid) on tafbw and ngsim
suites: [tafbw, ngsim]
modes: [nr, r]
overview: true  # first a score grid per suite and mode, then the paired deltas
simulator: {route_continuation: 0}
diagnostics: closed_loop
failure_counts: true
baseline: IDM
variants:
  - {label: IDM, planner: idm}
  - {label: Log replay, planner: log_replay}
  - {label: Constant velocity, planner: constant_velocity}
  - {label: G2DP unguided, planner: unguided}
  - {label: G2DP unguided shared noise, planner: unguided, overrides: {diffusion.noise: per_scenario}}
  - {label: G2DP grid, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
  - {label: G2DP grid shared noise, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, diffusion.noise: per_scenario}}
  - {label: G2DP-dagger unguided, planner: unguided, overrides: {model: dagger}}
  - {label: G2DP-dagger unguided shared noise, planner: unguided, overrides: {model: dagger, diffusion.noise: per_scenario}}
  - {label: G2DP-dagger grid, planner: grid_dagger, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
