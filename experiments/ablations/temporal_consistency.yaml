# Issue 21's second suspect: a fresh sample every 0.1 s. The unguided planner with new noise per
# call (today's default) against temporally consistent sampling: one noise draw shared by every
# call of a scenario (diffusion.noise: per_scenario), and a warm start from the previous plan
# noised to diffusion time t (diffusion.warm_start), on `tune` NR (every 4th scenario), where the
# choice is made; the recorded suites only report it (recorded_zero_shot.yaml). The diagnostics
# add the plan-to-plan change 1 s ahead (evaluation/plan_consistency.h).
name: temporal_consistency
description: fresh noise per call against shared noise and warm starts, unguided, tune NR
suites: [tune]
modes: [nr]
stride: 4
diagnostics: true
baseline: Per-call noise
variants:
  - {label: Per-call noise, planner: unguided}
  - {label: Shared noise, planner: unguided, overrides: {diffusion.noise: per_scenario}}
  - {label: Warm t=0.3, planner: unguided, overrides: {diffusion.warm_start: {t: 0.3, num_steps: 4}}}
  - {label: Warm t=0.5, planner: unguided, overrides: {diffusion.warm_start: {t: 0.5, num_steps: 6}}}
  - {label: Warm t=0.7, planner: unguided, overrides: {diffusion.warm_start: {t: 0.7, num_steps: 8}}}
  - {label: Shared noise + warm t=0.5, planner: unguided, overrides: {diffusion.noise: per_scenario, diffusion.warm_start: {t: 0.5, num_steps: 6}}}
  - {label: Shared noise + warm t=0.3, planner: unguided, overrides: {diffusion.noise: per_scenario, diffusion.warm_start: {t: 0.3, num_steps: 4}}}
