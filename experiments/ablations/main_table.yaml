# The paper's main table: baselines, the diffusion planner unguided, with sparse (oracle and
# predicted) and grid guidance, and the dagger model, each without and with the pdm and ipopt
# refiners, on every reporting suite, NR and R. grid_dagger needs checkpoints/denoiser_dagger
# (`g2dp train denoiser --config experiments/configs/denoiser_dagger.yaml`); without it its rows
# are failed rows that say so, shown as such, never dropped.
# The hard-type suite is `hard_large` (504 scenes, the `hard` recipe with its own seed), not
# `hard` (168): on 168 scenes the paired interval of a score delta is +-3 to +-5 points, as wide
# as the effects the table compares; on 504 it is +-0.6 (grid against unguided) to +-2.8 (with
# pdm against without; docs/guidance.md, "On a larger suite"). The switch was made on
# 2026-12-24, before any hard-type row had run.
# It took 22h38 of job time, 11h19 on two processes here (`g2dp experiment cost`; the ipopt rows
# are two thirds of it), more than one sitting: it ran as two shards, resumed from the rows so far
# (README, "Experiments"), and its rows are experiments/results/main_table.csv.gz
# (docs/main_table.md). To rerun rows in a fresh checkout:
#   for k in 1 2; do g2dp experiment run experiments/ablations/main_table.yaml --shard $k/2 \
#     --threads 1 --resume-from experiments/results/main_table.csv.gz --rerun suite=... & done; wait
name: main_table
description: Every planner x refiner on val, hard_large, interplan, ngsim and tafbw (NR, R)
suites: [val, hard_large, interplan, ngsim, tafbw]
modes: [nr, r]
baseline: G2DP unguided
overview: true  # first the paper's layout: a column per suite and mode
variants:
  - {label: Log replay, planner: log_replay}
  - {label: IDM, planner: idm}
  - {label: Constant velocity, planner: constant_velocity}
  - {label: G2DP unguided, planner: unguided}
  - {label: G2DP unguided + pdm, planner: unguided, refiner: pdm}
  - {label: G2DP unguided + ipopt, planner: unguided, refiner: ipopt}
  - {label: Sparse (Oracle), planner: sparse_oracle}
  - {label: Sparse (Oracle) + pdm, planner: sparse_oracle, refiner: pdm}
  - {label: Sparse (Oracle) + ipopt, planner: sparse_oracle, refiner: ipopt}
  - {label: Sparse (predicted), planner: sparse_predicted}
  - {label: Sparse (predicted) + pdm, planner: sparse_predicted, refiner: pdm}
  - {label: Sparse (predicted) + ipopt, planner: sparse_predicted, refiner: ipopt}
  - {label: G2DP grid, planner: grid}
  - {label: G2DP grid + pdm, planner: grid, refiner: pdm}
  - {label: G2DP grid + ipopt, planner: grid, refiner: ipopt}
  - {label: G2DP-dagger grid, planner: grid_dagger}
  - {label: G2DP-dagger grid + pdm, planner: grid_dagger, refiner: pdm}
  - {label: G2DP-dagger grid + ipopt, planner: grid_dagger, refiner: ipopt}
