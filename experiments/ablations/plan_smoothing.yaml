# Zero-shot on recorded traffic (issue 21): the sampled plan smoothed in time. The DiT decodes the
# 30 future poses in 6 tokens of 5, each by one linear read-out, and the plan's speed jumps at
# every token boundary: the second difference of the positions there is ~15x its size inside a
# token on `tune`, ~29x on `tafbw`, where plans often hold still for a token and then jump
# (docs/recorded_data.md, "The DiT's token boundaries"). diffusion.plan_smoothing: lambda smooths
# poses 1..30 over time with pose 0 fixed (a Whittaker smoother, diffusion/plan_smoothing.h).
# The candidates 3 / 10 / 30 come from the filter's gain at the 5-pose token period (15 %, 5 %,
# 2 %) against a 3 s manoeuvre (99 %, 98 %, 95 %), not from a reporting suite. The rule, fixed
# before the run: the recommended lambda is the one with the highest mean of the `tune` NR and R
# scores whose `tune` NR and R intervals against G2DP unguided both exclude a loss (upper bound of
# neither below 0); `ngsim` and `tafbw` report it. The S = 4 variant (lambda 10, the middle
# candidate, fixed before the run) tests selection by consistency with the previous plan
# (diffusion.select: consistent) on top, at four times the sampling cost.
# The two speed-up variants were added after that run, to test its reading of the comfort
# failures that remained (plans that ask for more acceleration than the ego can take comfortably):
# the smoothed plan re-timed so that its speed rises from the ego's by at most 1 or 2 m/s^2
# (diffusion.max_speed_up, CapSpeedUp in diffusion/diffusion_planner.h; slowing down untouched).
# 2 sits under nuPlan's 2.40 m/s^2 bound, 1 leaves the tracker a margin; both were fixed before
# their run, and the same rule on `tune` decides between them.
# The two grid variants (the shipped grid planner, without and with the lambda that the rule
# recommended for unguided, 10) were added then, to report the grid planner on the same suites.
# The two G2DP-smooth variants (added on 2026-12-24) fix the token boundaries in training instead
# of after sampling: checkpoints/denoiser_smooth is the shipped recipe with the second-difference
# term in its loss (experiments/configs/denoiser_smooth.yaml, w = 100 fixed before training). The
# rule, fixed before their run: the model would replace the shipped one only if, on `tune`, its
# unguided interval against G2DP unguided shows a gain (lower bound above 0) in NR or R and a
# loss (upper bound below 0) in neither, as for every shipped change; `ngsim` and `tafbw` report
# it. Its two variants on top (the model's plan smoothed at lambda 10, and that with the speed-up
# capped at 2 m/s^2, the overrides of the earlier variants) were added after the model's first
# run had gained on the recorded suites but not on `tune`, to see whether the two fixes add up;
# the same rule decides.
# The rows of this file were measured before simulator.route_continuation became 200 m by
# default (2026-12-24, experiments/ablations/route_continuation.yaml): on the recorded suites the
# planners were shown the recorded route as it ends, which `simulator:` below pins. On the
# procedural suites the setting changes nothing.
name: plan_smoothing
description: the unguided plan smoothed in time (the DiT's token boundaries) and its speed-up capped, on tune, ngsim and tafbw, NR and R
suites: [tune, ngsim, tafbw]
modes: [nr, r]
simulator: {route_continuation: 0}
diagnostics: closed_loop
failure_counts: true
baseline: G2DP unguided
comparisons:
  - [G2DP-smooth unguided, G2DP unguided]
  - [G2DP-smooth unguided, smoothed lambda 10]
  - [G2DP-smooth unguided, IDM]
  - [G2DP-smooth grid, IDM]
variants:
  - {label: IDM, planner: idm}
  - {label: G2DP unguided, planner: unguided}
  - {label: smoothed lambda 3, planner: unguided, overrides: {diffusion.plan_smoothing: 3.0}}
  - {label: smoothed lambda 10, planner: unguided, overrides: {diffusion.plan_smoothing: 10.0}}
  - {label: smoothed lambda 30, planner: unguided, overrides: {diffusion.plan_smoothing: 30.0}}
  - {label: smoothed lambda 10 + S=4 consistent, planner: unguided, overrides: {diffusion.plan_smoothing: 10.0, diffusion.num_samples: 4, diffusion.select: consistent}}
  - {label: smoothed lambda 10 + speed-up <= 2 m/s^2, planner: unguided, overrides: {diffusion.plan_smoothing: 10.0, diffusion.max_speed_up: 2.0}}
  - {label: smoothed lambda 10 + speed-up <= 1 m/s^2, planner: unguided, overrides: {diffusion.plan_smoothing: 10.0, diffusion.max_speed_up: 1.0}}
  - {label: G2DP grid, planner: grid}
  - {label: G2DP grid smoothed lambda 10, planner: grid, overrides: {diffusion.plan_smoothing: 10.0}}
  - {label: G2DP-smooth unguided, planner: unguided, overrides: {model: smooth}}
  - {label: G2DP-smooth grid, planner: grid, overrides: {model: smooth}}
  - {label: G2DP-smooth smoothed lambda 10, planner: unguided, overrides: {model: smooth, diffusion.plan_smoothing: 10.0}}
  - {label: G2DP-smooth smoothed lambda 10 + speed-up <= 2 m/s^2, planner: unguided, overrides: {model: smooth, diffusion.plan_smoothing: 10.0, diffusion.max_speed_up: 2.0}}
