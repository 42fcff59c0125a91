# Zero-shot on recorded traffic (issue 21): the route the planner is shown. The recorded suites
# end their route at the recorded ego's last lane: on `ngsim` the route runs 28-175 m ahead of the
# start (10th-90th percentile over the scenes), on `tafbw` 9-81 m; on `tune` 222-668 m, where it
# ends with the map, and nuPlan's routes also run on past the scenario. No training scene shows a
# route that ends, and on recorded scenes the model brakes towards the route's end: on the first
# 30 `ngsim` scenes G2DP-smooth unguided slows from 11.4 to 2.1 m/s where IDM holds 10.7 m/s, with
# the agents removed as well as with them, and with the lanes' ends extended by 150 m as well as
# without (docs/recorded_data.md, "The route's end"). simulator.route_continuation: L runs the
# route on past its last lane along lane successors, straight on at forks, for L m
# (ContinuedRoute, core/scenario.h); the metrics keep the scenario's own route and expert.
# L = 200 m was fixed before the run: the 100 m map radius plus the 8 s plan at the 13.9 m/s limit
# of the recorded suites (111 m). The rule, fixed before the run: the continuation becomes the
# simulator's default only if on `tune` no variant with it loses against the same variant without
# it (upper bound below 0) in NR or R; `ngsim` and `tafbw` report it. On `tune` every row with it
# equals the row without it (no procedural route's last lane has a successor), so by the rule it
# became the default, 200 m, after the run (2026-12-24); the variants without it now say
# route_continuation: 0, which is what they ran with then.
# G2DP-close (added after that run, the same day) is G2DP-smooth's recipe trained on
# `train_close`: close, dense traffic (experiments/configs/denoiser_close.yaml), because on US-101
# the first plan starts a median 9.0 m/s below the ego behind leads at 0.7-1.4 s headway, which
# `train` hardly has. The rule, fixed before its run, is the shipping rule: it replaces the shipped
# model only if on `tune` its interval against G2DP unguided (both with the continuation) shows a
# gain (lower bound above 0) in NR or R and a loss (upper bound below 0) in neither; `ngsim` and
# `tafbw` report it.
name: route_continuation
description: the planner's route run on 200 m past its last lane, for IDM and the learned planners, on tune, ngsim and tafbw, NR and R
suites: [tune, ngsim, tafbw]
modes: [nr, r]
overview: true  # first a score grid per suite and mode, then the paired deltas
diagnostics: closed_loop
failure_counts: true
baseline: G2DP unguided
comparisons:
  - [IDM + route 200 m, IDM]
  - [G2DP unguided + route 200 m, G2DP unguided]
  - [G2DP grid + route 200 m, G2DP grid]
  - [G2DP-smooth unguided + route 200 m, G2DP-smooth unguided]
  - [G2DP-smooth grid + route 200 m, G2DP-smooth grid]
  - [G2DP unguided + route 200 m, IDM + route 200 m]
  - [G2DP grid + route 200 m, IDM + route 200 m]
  - [G2DP-smooth unguided + route 200 m, IDM + route 200 m]
  - [G2DP-smooth grid + route 200 m, IDM + route 200 m]
  - [G2DP-close unguided + route 200 m, G2DP unguided + route 200 m]
  - [G2DP-close unguided + route 200 m, G2DP-smooth unguided + route 200 m]
  - [G2DP-close unguided + route 200 m, IDM + route 200 m]
variants:
  - {label: IDM, planner: idm, simulator: {route_continuation: 0}}
  - {label: G2DP unguided, planner: unguided, simulator: {route_continuation: 0}}
  - {label: G2DP grid, planner: grid, simulator: {route_continuation: 0}}
  - {label: G2DP-smooth unguided, planner: unguided, overrides: {model: smooth}, simulator: {route_continuation: 0}}
  - {label: G2DP-smooth grid, planner: grid, overrides: {model: smooth}, simulator: {route_continuation: 0}}
  - {label: IDM + route 200 m, planner: idm, simulator: {route_continuation: 200}}
  - {label: G2DP unguided + route 200 m, planner: unguided, simulator: {route_continuation: 200}}
  - {label: G2DP grid + route 200 m, planner: grid, simulator: {route_continuation: 200}}
  - {label: G2DP-smooth unguided + route 200 m, planner: unguided, overrides: {model: smooth}, simulator: {route_continuation: 200}}
  - {label: G2DP-smooth grid + route 200 m, planner: grid, overrides: {model: smooth}, simulator: {route_continuation: 200}}
  - {label: G2DP-close unguided + route 200 m, planner: unguided, overrides: {model: close}, simulator: {route_continuation: 200}}
