# The paper's occupancy-weight curve: psi = gamma O + (1 - gamma) R for gamma in {0, ..., 1}, grid
# guidance, on the tuning suite (the default gamma is chosen here).
name: occupancy_gamma
description: grid guidance, gamma 0 .. 1, tune NR
suites: [tune]
modes: [nr]
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: gamma 0, planner: grid, overrides: {cost_volume.gamma: 0.0}}
  - {label: gamma 0.2, planner: grid, overrides: {cost_volume.gamma: 0.2}}
  - {label: gamma 0.4, planner: grid, overrides: {cost_volume.gamma: 0.4}}
  - {label: gamma 0.6, planner: grid, overrides: {cost_volume.gamma: 0.6}}
  - {label: gamma 0.8, planner: grid, overrides: {cost_volume.gamma: 0.8}}
  - {label: gamma 0.9, planner: grid, overrides: {cost_volume.gamma: 0.9}}
  - {label: gamma 0.95, planner: grid, overrides: {cost_volume.gamma: 0.95}}
  - {label: gamma 1.0, planner: grid, overrides: {cost_volume.gamma: 1.0}}
