# The paper's guidance-modality table (Test14-hard NR: None / Sparse / Grid, every metric), with
# the shipped planner files. Reported on `hard`; nothing is chosen here.
# Its `Grid` rows were measured at the grid planner's defaults before grid_defaults.yaml and
# footprint_aggregation.yaml (lambda 5, gamma 0.95, top-15 footprint): pinned to what was run.
# `Grid (tuned defaults)` is the shipped grid planner (lambda 2.5, gamma 0.6, top-10, one
# prediction per 5 calls); its rows are guidance_report.yaml's `Grid` NR rows (same planner,
# scenarios and seed, run on 2026-12-21 by a build of 05741d6), copied under this label.
name: guidance_modality
description: None / Sparse (Oracle) / Grid on hard NR, the grid planner at the defaults of 0f548f4 (a fresh occupancy prediction every call) and at the tuned ones
suites: [hard]
modes: [nr]
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Sparse (Oracle), planner: sparse_oracle}
  # Measured before the cost volume's refresh_calls default became 5 (predictions reused for 4
  # calls, docs/occupancy.md; -0.01 [-0.02, +0.01] on tune): pinned to what was run.
  - {label: Grid, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1}}
  - {label: Grid (tuned defaults), planner: grid}
