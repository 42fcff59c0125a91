# Refinement dependency (paper: +12.8 for the unguided planner against +4.1 for grid on
# Test14-hard): the same planner with minus without each refiner. The report's paired deltas
# against the baseline give with-minus-without for `None + X`; `Grid + X` minus `Grid` is the
# difference of two deltas (both against None, on the same scenarios).
# Every second `hard` scene (84), for time: a refined variant costs 3-4x an unguided one per call
# (docs/refinement.md). The None and Grid rows are guidance_report.yaml's None and Grid rows of
# those scenes (the same planners at their shipped defaults, same seed), copied under these
# labels.
name: refinement_dependency
description: unguided and grid, without and with pdm and ipopt, on hard NR and R
suites: [hard]
modes: [nr, r]
stride: 2
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: None + pdm, planner: unguided, refiner: pdm}
  - {label: None + ipopt, planner: unguided, refiner: ipopt}
  - {label: Grid, planner: grid}
  - {label: Grid + pdm, planner: grid, refiner: pdm}
  - {label: Grid + ipopt, planner: grid, refiner: ipopt}
dependency: [[None, None + pdm, Grid, Grid + pdm], [None, None + ipopt, Grid, Grid + ipopt]]
