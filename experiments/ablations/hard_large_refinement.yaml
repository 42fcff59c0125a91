# The refinement dependency (the paper's: grid gains less from post-hoc refinement than unguided)
# on the 504-scene hard_large suite, NR: unguided and the shipped grid planner, each without and
# with the shipped pdm refiner (experiments/configs/refine_pdm.yaml). The None and Grid rows are
# hard_large.yaml's (copied with --resume-from). Nothing is chosen here.
name: hard_large_refinement
description: unguided and grid, each without and with pdm, on hard_large NR
suites: [hard_large]
modes: [nr]
diagnostics: closed_loop
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: None + pdm, planner: unguided, refiner: pdm}
  - {label: Grid, planner: grid}
  - {label: Grid + pdm, planner: grid, refiner: pdm}
dependency: [[None, None + pdm, Grid, Grid + pdm]]
