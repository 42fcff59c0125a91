# Beyond the paper: the occupancy predictor behind the cost volume - the logged futures (oracle,
# privileged), constant velocity, the shipped U-Net - with the grid planner's other defaults.
name: predictor
description: grid guidance with oracle / constant-velocity / U-Net occupancy, tune NR and R
suites: [tune]
modes: [nr, r]
diagnostics: true
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Grid (oracle), planner: grid, overrides: {occupancy: oracle}}
  - {label: Grid (constant velocity), planner: grid, overrides: {occupancy: constant_velocity}}
  - {label: Grid (U-Net), planner: grid}
