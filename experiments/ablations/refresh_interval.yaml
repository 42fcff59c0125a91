# How often the grid planner predicts occupancy, at its tuned defaults (lambda 2.5, gamma 0.6,
# top-10): one U-Net prediction serves cost_volume.refresh_calls calls, reused in the later ego
# frames with its slices shifted by the elapsed time (occupancy/cost_volume_builder.h). A
# predicting call costs about 12 ms beyond an unguided one at the shipped size, a reused call
# about what an unguided one does, so the interval sets the mean cost of a grid call (the rows'
# planner_ms; docs/occupancy.md). occupancy_refresh.yaml measured it at the old defaults on a
# quarter of `tune`, NR; this file measures it on the whole tuning suite, NR and R. The rule, fixed
# before the run: the shipped interval becomes the largest one whose paired score delta against
# refresh 5 (the default until then) excludes 0 downwards in neither mode. Every row is run here,
# without open-loop diagnostics, so that planner_ms is the planner's alone; refresh 5 is
# predictor.yaml's Grid (U-Net) rerun by a build with the sparse stem (2c8059a), which checks that
# the stem leaves closed-loop scores unchanged.
# Outcome (docs/occupancy.md): refresh 10 excluded 0 downwards in NR, so refresh 5 stays; refresh
# 20, which the rule's letter would allow, was not taken because a shorter interval failed.
name: refresh_interval
description: grid guidance at its tuned defaults, one U-Net prediction per 1 / 5 / 10 / 20 calls, tune NR and R
suites: [tune]
modes: [nr, r]
baseline: refresh 5
variants:
  - {label: None, planner: unguided}
  - {label: refresh 1, planner: grid, overrides: {cost_volume.refresh_calls: 1}}
  - {label: refresh 5, planner: grid, overrides: {cost_volume.refresh_calls: 5}}
  - {label: refresh 10, planner: grid, overrides: {cost_volume.refresh_calls: 10}}
  - {label: refresh 20, planner: grid, overrides: {cost_volume.refresh_calls: 20}}
