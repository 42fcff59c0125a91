# Zero-shot on recorded traffic (issue 21): what kind of at-fault collision the learned planner
# has where IDM has none. The closed-loop diagnostics count each run's at-fault first contacts
# by nuPlan's classification (evaluation/metrics.h 2.1): the ego's front into a moving track
# (active front), into a stopped one (stopped track), a side contact while the ego is between
# lanes or off them (active lateral), and those with a pedestrian or cyclist. The variants are
# the ones the recorded-data sections report, with their labels there: the shipped planners, and
# the smoothed and speed-capped plan (plan_smoothing.yaml, not shipped), on both recorded suites,
# NR and R, against IDM. Nothing here is chosen: it is an analysis, on rows that other
# experiments also run (the same runs under the same labels).
# The rows of this file were measured before simulator.route_continuation became 200 m by
# default (2026-12-24, experiments/ablations/route_continuation.yaml): on the recorded suites the
# planners were shown the recorded route as it ends, which `simulator:` below pins. On the
# procedural suites the setting changes nothing.
name: recorded_collisions
description: at-fault collisions by type on the recorded suites, the learned planners against IDM
suites: [ngsim, tafbw]
modes: [nr, r]
simulator: {route_continuation: 0}
diagnostics: closed_loop
failure_counts: true
baseline: IDM
variants:
  - {label: IDM, planner: idm}
  - {label: G2DP unguided, planner: unguided}
  - {label: G2DP grid, planner: grid}
  - {label: smoothed lambda 10 + speed-up <= 1 m/s^2, planner: unguided, overrides: {diffusion.plan_smoothing: 10.0, diffusion.max_speed_up: 1.0}}
