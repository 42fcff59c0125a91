# Does the grid-guidance mechanism move plans away from future occupancy? One factor at a time
# against unguided, with the open-loop diagnostics of every call (experiments/assembly/
# open_loop_diagnostics.h): occupancy source, the final guided correction (window through the
# denoise-to-zero evaluation), the route term (gamma 1: occupancy only), a footprint with a
# safety margin (inflation), a cap on the position shift of one correction (max_shift_m), and
# sampling instead of gradients (S candidates, the one of lowest grid energy kept; their cost is
# the rows' planner_ms). Every grid variant predicts occupancy anew at each call
# (cost_volume.refresh_calls: 1), so that the study sees guidance, not the reuse approximation.
# On the tuning suite (every 8th scenario of it), NR; nothing here is reported
# on `hard` or `interplan`.
# Its grid rows were measured at the grid planner's defaults before grid_defaults.yaml and
# footprint_aggregation.yaml (lambda 5, gamma 0.95, top-15 footprint): pinned to what was run.
name: guidance_mechanism
description: grid guidance mechanism, one factor at a time, tune NR (every 8th scenario), with open-loop diagnostics
suites: [tune]
modes: [nr]
stride: 8
diagnostics: true
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Grid (U-Net), planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1}}
  - {label: Grid (oracle), planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, occupancy: oracle}}
  - {label: Grid (oracle) to the end, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, occupancy: oracle, guidance.window: [7, 10]}}
  - {label: Grid (oracle) gamma 1, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.refresh_calls: 1, occupancy: oracle, cost_volume.gamma: 1.0}}
  - {label: Grid (oracle) inflation 1 m, planner: grid, overrides: {guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, occupancy: oracle, "guidance.terms": [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 1.0}}]}}
  - {label: Grid (U-Net) cap 0.5 m, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, guidance.max_shift_m: 0.5}}
  - {label: Grid (U-Net) cap 1 m, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, guidance.max_shift_m: 1.0}}
  - {label: Grid (U-Net) inflation 1 m, planner: grid, overrides: {guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, "guidance.terms": [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 1.0}}]}}
  - {label: Grid (U-Net) inflation 1 m cap 1 m, planner: grid, overrides: {guidance.scale: 5.0, cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, guidance.max_shift_m: 1.0, "guidance.terms": [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 1.0}}]}}
  - {label: Select S=4 by grid energy, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, guidance.scale: 0.0, diffusion.num_samples: 4, diffusion.select: lowest_energy}}
  - {label: Select S=16 by grid energy, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], cost_volume.gamma: 0.95, cost_volume.refresh_calls: 1, guidance.scale: 0.0, diffusion.num_samples: 16, diffusion.select: lowest_energy}}
