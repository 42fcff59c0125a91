# Beyond the paper: S candidates per planning call instead of one (issues 18 and 19, "sampling
# instead of gradients"), on the tuning suite, NR, at the grid planner's defaults. Each selection
# rule of DiffusionPlannerOptions::select that differs from S = 1:
#   - medoid: the candidate with the least summed distance to the others (unguided; no energy);
#   - lowest_energy at guidance scale 0: the candidate of least grid energy (the shipped cost
#     volume, U-Net, refreshed every 5 calls), no gradient step - selection instead of guidance;
#   - lowest_energy with guidance: the shipped grid planner with S = 4.
# ("first" at S > 1 is S = 1 with other noise.) Their cost is the rows' planner ms per call.
# The None and Grid rows are refresh_interval.yaml's None and refresh 5 rows on tune NR (same
# scenarios, seed, build arithmetic and planner files), copied under these labels.
name: samples
description: S = 1 / 4 / 16 candidates per call, selected by medoid or by grid energy, unguided and grid, tune NR
suites: [tune]
modes: [nr]
baseline: None
latency: true
variants:
  - {label: None, planner: unguided}
  - {label: Grid, planner: grid}
  - {label: None S=4 medoid, planner: unguided, overrides: {diffusion.num_samples: 4, diffusion.select: medoid}}
  - {label: None S=16 medoid, planner: unguided, overrides: {diffusion.num_samples: 16, diffusion.select: medoid}}
  - {label: Select S=4 by grid energy, planner: grid, overrides: {guidance.scale: 0.0, diffusion.num_samples: 4, diffusion.select: lowest_energy}}
  - {label: Select S=16 by grid energy, planner: grid, overrides: {guidance.scale: 0.0, diffusion.num_samples: 16, diffusion.select: lowest_energy}}
  - {label: Grid S=4, planner: grid, overrides: {diffusion.num_samples: 4, diffusion.select: lowest_energy}}
