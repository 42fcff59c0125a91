# Issue 19's report: the shipped `grid` planner (its defaults as committed: U-Net occupancy,
# lambda 5, window [7, 8], top-15 footprint, prediction reused for 5 calls) against unguided on
# `hard`, NR and R, with paired intervals. `hard` was not used to choose any of these defaults
# (guidance_mechanism.yaml and occupancy_refresh.yaml chose on `tune`; lambda 5 was chosen on
# `hard` before the tune split and is kept, not re-chosen here).
name: guidance_report
description: the shipped grid planner against unguided, hard NR and R
suites: [hard]
modes: [nr, r]
diagnostics: closed_loop
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Grid, planner: grid}
