# Beyond the paper: where the guidance gradient enters - at the x0 prediction with a
# straight-through Jacobian (Diffusion Planner's) or back-propagated through the denoiser.
name: injection
description: grid guidance, x0_straight_through vs backprop, tune NR and R
suites: [tune]
modes: [nr, r]
diagnostics: true
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Grid straight-through, planner: grid}
  - {label: Grid backprop, planner: grid, overrides: {guidance.injection: backprop}}
