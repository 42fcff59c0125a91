# The paper's guidance scale x window heatmap (reactive): grid guidance at scales around the
# shipped 2.5 and windows ending at the last solver step or before it, on the tuning suite, at
# the grid planner's other defaults (gamma 0.6, top-10, refresh 5). The rows of None and of the
# shipped cell (scale 2.5 window [7, 8]) are refresh_interval.yaml's None and refresh 5 rows (same
# scenarios, seed, build arithmetic and planner files), copied under these labels. The rule, fixed
# before the run: the shipped scale and window change only if a cell's paired score delta against
# the shipped cell excludes 0 upwards on tune R; such a cell is then checked on tune NR before it
# ships.
name: scale_window
description: grid guidance, scale x window, tune R
suites: [tune]
modes: [r]
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: 'scale 1.0 window [7, 8]', planner: grid, overrides: {guidance.scale: 1.0, guidance.window: [7, 8]}}
  - {label: 'scale 1.0 window [6, 8]', planner: grid, overrides: {guidance.scale: 1.0, guidance.window: [6, 8]}}
  - {label: 'scale 1.0 window [5, 8]', planner: grid, overrides: {guidance.scale: 1.0, guidance.window: [5, 8]}}
  - {label: 'scale 1.0 window [8, 9]', planner: grid, overrides: {guidance.scale: 1.0, guidance.window: [8, 9]}}
  - {label: 'scale 1.0 window [4, 9]', planner: grid, overrides: {guidance.scale: 1.0, guidance.window: [4, 9]}}
  - {label: 'scale 2.5 window [7, 8]', planner: grid, overrides: {guidance.scale: 2.5, guidance.window: [7, 8]}}
  - {label: 'scale 2.5 window [6, 8]', planner: grid, overrides: {guidance.scale: 2.5, guidance.window: [6, 8]}}
  - {label: 'scale 2.5 window [5, 8]', planner: grid, overrides: {guidance.scale: 2.5, guidance.window: [5, 8]}}
  - {label: 'scale 2.5 window [8, 9]', planner: grid, overrides: {guidance.scale: 2.5, guidance.window: [8, 9]}}
  - {label: 'scale 2.5 window [4, 9]', planner: grid, overrides: {guidance.scale: 2.5, guidance.window: [4, 9]}}
  - {label: 'scale 5.0 window [7, 8]', planner: grid, overrides: {guidance.scale: 5.0, guidance.window: [7, 8]}}
  - {label: 'scale 5.0 window [6, 8]', planner: grid, overrides: {guidance.scale: 5.0, guidance.window: [6, 8]}}
  - {label: 'scale 5.0 window [5, 8]', planner: grid, overrides: {guidance.scale: 5.0, guidance.window: [5, 8]}}
  - {label: 'scale 5.0 window [8, 9]', planner: grid, overrides: {guidance.scale: 5.0, guidance.window: [8, 9]}}
  - {label: 'scale 5.0 window [4, 9]', planner: grid, overrides: {guidance.scale: 5.0, guidance.window: [4, 9]}}
  - {label: 'scale 10.0 window [7, 8]', planner: grid, overrides: {guidance.scale: 10.0, guidance.window: [7, 8]}}
  - {label: 'scale 10.0 window [6, 8]', planner: grid, overrides: {guidance.scale: 10.0, guidance.window: [6, 8]}}
  - {label: 'scale 10.0 window [5, 8]', planner: grid, overrides: {guidance.scale: 10.0, guidance.window: [5, 8]}}
  - {label: 'scale 10.0 window [8, 9]', planner: grid, overrides: {guidance.scale: 10.0, guidance.window: [8, 9]}}
  - {label: 'scale 10.0 window [4, 9]', planner: grid, overrides: {guidance.scale: 10.0, guidance.window: [4, 9]}}
  - {label: 'scale 20.0 window [7, 8]', planner: grid, overrides: {guidance.scale: 20.0, guidance.window: [7, 8]}}
  - {label: 'scale 20.0 window [6, 8]', planner: grid, overrides: {guidance.scale: 20.0, guidance.window: [6, 8]}}
  - {label: 'scale 20.0 window [5, 8]', planner: grid, overrides: {guidance.scale: 20.0, guidance.window: [5, 8]}}
  - {label: 'scale 20.0 window [8, 9]', planner: grid, overrides: {guidance.scale: 20.0, guidance.window: [8, 9]}}
  - {label: 'scale 20.0 window [4, 9]', planner: grid, overrides: {guidance.scale: 20.0, guidance.window: [4, 9]}}
