# The paper's guidance scale x window heatmap (reactive): grid guidance at scales around the
# shipped 5 and windows ending at the last solver step or before it, on the tuning suite (the
# default scale and window are chosen here).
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
