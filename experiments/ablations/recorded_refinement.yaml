# Zero-shot on recorded traffic (issue 21): does post-hoc refinement close the learned planner's
# gap to IDM on the recorded suites, as it does part of it on `hard` (refinement_dependency.yaml)?
# The shipped refiners at their defaults (experiments/configs/refine_pdm.yaml, refine_ipopt.yaml)
# after the shipped unguided and grid planners, and pdm after the smoothed, speed-capped plan
# (plan_smoothing.yaml; not shipped), on both recorded suites, NR and R, against IDM, with the
# at-fault collisions by type (diagnostics: closed_loop). Nothing here is chosen: the refiners'
# weights were set on the procedural suites; this reports them zero-shot. The IDM and G2DP
# unguided rows are the same runs as recorded_collisions.yaml's. G2DP-smooth unguided + pdm (added
# on 2026-12-24) is pdm after the model trained with the second-difference loss
# (checkpoints/denoiser_smooth, plan_smoothing.yaml): does pdm keep a smoother sample more often?
# The ipopt rows were rerun that day for their refine_* diagnostics (metrics unchanged).
# The rows of this file were measured before simulator.route_continuation became 200 m by
# default (2026-12-24, experiments/ablations/route_continuation.yaml): on the recorded suites the
# planners were shown the recorded route as it ends, which `simulator:` below pins. On the
# procedural suites the setting changes nothing. The three "+ route 200 m" variants (added on
# 2026-12-24) are IDM and the shipped refined planners at the new default, each compared with
# IDM at it.
name: recorded_refinement
description: the shipped refiners after the learned planners on the recorded suites, against IDM
suites: [ngsim, tafbw]
modes: [nr, r]
overview: true  # first a score grid per suite and mode, then the paired deltas
simulator: {route_continuation: 0}
diagnostics: closed_loop
failure_counts: true
baseline: IDM
comparisons:
  - [G2DP unguided + pdm + route 200 m, IDM + route 200 m]
  - [G2DP grid + pdm + route 200 m, IDM + route 200 m]
  - [G2DP unguided + pdm + route 200 m, G2DP unguided + pdm]
  - [G2DP grid + pdm + route 200 m, G2DP grid + pdm]
variants:
  - {label: IDM, planner: idm}
  - {label: G2DP unguided, planner: unguided}
  - {label: G2DP unguided + pdm, planner: unguided, refiner: pdm}
  - {label: G2DP unguided + ipopt, planner: unguided, refiner: ipopt}
  - {label: G2DP grid + pdm, planner: grid, refiner: pdm}
  - {label: smoothed lambda 10 + speed-up <= 1 m/s^2 + pdm, planner: unguided, refiner: pdm, overrides: {diffusion.plan_smoothing: 10.0, diffusion.max_speed_up: 1.0}}
  - {label: G2DP-smooth unguided + pdm, planner: unguided, refiner: pdm, overrides: {model: smooth}}
  - {label: IDM + route 200 m, planner: idm, simulator: {route_continuation: 200}}
  - {label: G2DP unguided + pdm + route 200 m, planner: unguided, refiner: pdm, simulator: {route_continuation: 200}}
  - {label: G2DP grid + pdm + route 200 m, planner: grid, refiner: pdm, simulator: {route_continuation: 200}}
