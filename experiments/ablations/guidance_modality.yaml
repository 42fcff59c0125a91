# The paper's guidance-modality table (Test14-hard NR: None / Sparse / Grid, every metric), with
# the shipped planner files. Reported on `hard`; nothing is chosen here.
name: guidance_modality
description: None / Sparse (Oracle) / Grid on hard NR, shipped defaults
suites: [hard]
modes: [nr]
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Sparse (Oracle), planner: sparse_oracle}
  - {label: Grid, planner: grid}
