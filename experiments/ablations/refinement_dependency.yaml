# Refinement dependency (paper: +12.8 for the unguided planner against +4.1 for grid on
# Test14-hard): the same planner with minus without each refiner. The report's paired deltas
# against the baseline give with-minus-without for `None + X`; `Grid + X` minus `Grid` is the
# difference of two deltas (both against None, on the same scenarios).
name: refinement_dependency
description: unguided and grid, without and with pdm and ipopt, on hard NR and R
suites: [hard]
modes: [nr, r]
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: None + pdm, planner: unguided, refiner: pdm}
  - {label: None + ipopt, planner: unguided, refiner: ipopt}
  - {label: Grid, planner: grid}
  - {label: Grid + pdm, planner: grid, refiner: pdm}
  - {label: Grid + ipopt, planner: grid, refiner: ipopt}
