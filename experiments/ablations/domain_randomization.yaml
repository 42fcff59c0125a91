# Zero-shot on recorded traffic with a randomised training distribution (issue 21;
# docs/recorded_data.md, "Procedural domain randomisation"): the shipped G2DP denoiser against the
# same recipe trained on `train_dr` (experiments/configs/denoiser_dr.yaml; lane widths, traffic
# density, coarse map polylines and agent tracking noise drawn per scene,
# scenarios/domain_randomization.h), unguided and grid-guided at the grid planner's defaults, on
# the recorded suites (zero-shot: neither model saw them) and on `tune` (the procedural tuning
# suite: does randomisation cost the scenes it was trained for?), NR and R, paired against the
# shipped model unguided. The randomisation ranges come from measured input statistics of the
# recorded suites (lane widths, polyline spacing, vehicle counts, position jitter), not from
# scores. Every row is run here (with the plan-to-plan diagnostics).
# G2DP-DR dynamics (experiments/configs/denoiser_dr_dynamics.yaml) adds the ego's current speed
# and acceleration to the randomised model's inputs: on the recorded suites the plans of the
# models without them start a median 1.8 m/s slower than the ego drives (docs/recorded_data.md,
# "The plan's speed against the ego's").
# G2DP-DR dropout (experiments/configs/denoiser_dr_dropout.yaml) is G2DP-DR dynamics trained with
# PlanTF's state dropout: the speed and acceleration inputs zeroed in half of the training
# samples, the remedy for a model that copies the ego's speed instead of reading the scene.
# What ships: the randomised weights are an option (`planner.model=dr`); the default model stays
# checkpoints/denoiser_g2dp, since changing it would change every committed table.
# The rows of this file were measured before simulator.route_continuation became 200 m by
# default (2026-12-24, experiments/ablations/route_continuation.yaml): on the recorded suites the
# planners were shown the recorded route as it ends, which `simulator:` below pins. On the
# procedural suites the setting changes nothing.
name: domain_randomization
description: G2DP trained on train against train_dr (domain randomisation), with and without the ego's speed as an input (raw or with state dropout), on tafbw, ngsim and tune
suites: [tafbw, ngsim, tune]
modes: [nr, r]
overview: true  # first a score grid per suite and mode, then the paired deltas
simulator: {route_continuation: 0}
diagnostics: closed_loop
failure_counts: true
baseline: G2DP unguided
variants:
  - {label: IDM, planner: idm}
  - {label: G2DP unguided, planner: unguided}
  - {label: G2DP-DR unguided, planner: unguided, overrides: {model: dr}}
  - {label: G2DP grid, planner: grid}
  - {label: G2DP-DR grid, planner: grid, overrides: {model: dr}}
  - {label: G2DP-DR dynamics unguided, planner: unguided, overrides: {model: dr_dynamics}}
  - {label: G2DP-DR dropout unguided, planner: unguided, overrides: {model: dr_dropout}}
