# Does pdm's comfort term keep the driven trajectory comfortable when it reads the driven states
# before the rollout (pdm.comfort_history_steps, refine/pdm_refiner.h)? PDM-Closed scores each
# proposal's comfort on its own rollout, so a proposal whose acceleration jumps from the driven
# one is not penalised, and on the recorded suites pdm's driven trajectories fail comfort more
# often than IDM's (docs/recorded_data.md, "Post-hoc refinement on the recorded suites"). The
# sweep runs on `tune`; the rule, fixed before the run: the H with the highest mean of the NR and
# R scores among the values not measurably below H = 0 in either mode, and H = 0 when none is
# above it. recorded_refinement.yaml reports the chosen value on the recorded suites. The default
# stays 0 (PDM-Closed's) until every pdm row of the committed experiments is rerun with it.
name: pdm_comfort_history
description: pdm's comfort read over the last H driven states and the rollout, H in {0, 10, 20}, on tune
suites: [tune]
modes: [nr, r]
baseline: G2DP unguided + pdm
failure_counts: true
variants:
  - {label: G2DP unguided + pdm, planner: unguided, refiner: pdm}
  - {label: G2DP unguided + pdm + comfort history 10, planner: unguided, refiner: pdm, refiner_overrides: {pdm.comfort_history_steps: 10}}
  - {label: G2DP unguided + pdm + comfort history 20, planner: unguided, refiner: pdm, refiner_overrides: {pdm.comfort_history_steps: 20}}
