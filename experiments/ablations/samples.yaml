# Beyond the paper: S candidates per call instead of one, unguided and grid-guided, the plan
# selected by the diffusion planner's own rule, at S in {1, 4, 16}.
name: samples
description: S = 1 / 4 / 16 samples, unguided and grid, tune NR
suites: [tune]
modes: [nr]
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: None S=4, planner: unguided, overrides: {diffusion.num_samples: 4}}
  - {label: None S=16, planner: unguided, overrides: {diffusion.num_samples: 16}}
  - {label: Grid, planner: grid}
  - {label: Grid S=4, planner: grid, overrides: {diffusion.num_samples: 4}}
  - {label: Grid S=16, planner: grid, overrides: {diffusion.num_samples: 16}}
