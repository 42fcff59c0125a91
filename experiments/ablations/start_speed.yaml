# Zero-shot on recorded traffic (issue 21): the plan re-timed at inference to start at the ego's
# speed. On the recorded suites the shipped model's plans start a median 1.8 m/s slower than the
# ego drives, one call in ten by 6 m/s or more, and the tracker brakes and speeds up from call
# to call (docs/recorded_data.md, "The plan's speed against the ego's"). Models that see the
# speed copy it instead (G2DP-DR dynamics, dropout: domain_randomization.yaml). Here the model
# is unchanged: each plan keeps its path, and its timing is blended from the ego's speed at pose 1
# back to the sampled speed profile over 10 poses (1 s; diffusion.anchor_speed_poses,
# AnchorStartSpeed in diffusion/diffusion_planner.h). The 10 poses were fixed before the run, not
# tuned. With them comfort did not recover: the plan still falls to its own speed, only within the
# first second. The 3 s variant, added after that run to test this reading (not to choose a
# setting), blends over the whole plan. `tune` checks that the procedural scenes, where the gap
# is small, lose nothing.
# The IDM and G2DP unguided rows are domain_randomization.yaml's (same scenarios, seed and
# planner files), copied under these labels.
# The rows of this file were measured before simulator.route_continuation became 200 m by
# default (2026-12-24, experiments/ablations/route_continuation.yaml): on the recorded suites the
# planners were shown the recorded route as it ends, which `simulator:` below pins. On the
# procedural suites the setting changes nothing.
name: start_speed
description: the unguided plan re-timed to start at the ego's speed, on tafbw, ngsim and tune, NR and R
suites: [tafbw, ngsim, tune]
modes: [nr, r]
simulator: {route_continuation: 0}
diagnostics: closed_loop
failure_counts: true
baseline: G2DP unguided
variants:
  - {label: IDM, planner: idm}
  - {label: G2DP unguided, planner: unguided}
  - {label: G2DP unguided anchored to the ego speed (1 s), planner: unguided, overrides: {diffusion.anchor_speed_poses: 10}}
  - {label: G2DP unguided anchored to the ego speed (3 s), planner: unguided, overrides: {diffusion.anchor_speed_poses: 30}}
