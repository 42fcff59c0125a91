# The paper's main table: baselines, the diffusion planner unguided, with sparse (oracle and
# predicted) and grid guidance, and the dagger model, each without and with the pdm and ipopt
# refiners, on every reporting suite, NR and R. grid_dagger needs checkpoints/denoiser_dagger
# (`g2dp train denoiser --config experiments/configs/denoiser_dagger.yaml`); without it its rows
# are failed rows that say so, shown as such, never dropped.
# It takes about 9 h on two workers here (ipopt rows are two thirds of it), more than one
# sitting: the rows so far are committed in experiments/results/partial/main_table.csv.gz (read by
# no table), and `g2dp experiment run experiments/ablations/main_table.yaml --resume-from
# experiments/results/partial/main_table.csv.gz` goes on from them.
name: main_table
description: Every planner x refiner on val, hard, interplan, ngsim and tafbw (NR, R)
suites: [val, hard, interplan, ngsim, tafbw]
modes: [nr, r]
baseline: G2DP unguided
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
