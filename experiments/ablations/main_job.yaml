# The README's main job: the toolkit's own question on the built-in benchmark - does guidance
# replace post-hoc refinement? None / Sparse (predicted) / Grid, each without and with the pdm
# refiner, on a stratified fifth of `val` (every 5th scenario: 4 per type), NR.
name: main_job
description: None / Sparse / Grid without and with pdm, a fifth of val, NR
suites: [val]
modes: [nr]
stride: 5
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Sparse, planner: sparse_predicted}
  - {label: Grid, planner: grid}
  - {label: None + pdm, planner: unguided, refiner: pdm}
  - {label: Sparse + pdm, planner: sparse_predicted, refiner: pdm}
  - {label: Grid + pdm, planner: grid, refiner: pdm}
