# The main table's interPlan part (issue 18), per scenario type: the baselines and the shipped
# learned planners on `interplan` (90 scenes, 30 each of nudge_around_parked_vehicle,
# high_traffic, jaywalking_pedestrian; `g2dp scenarios generate --suite interplan`), NR and R,
# against G2DP unguided with paired intervals. A reporting suite: nothing is chosen on it.
# Its grid rows were measured at the grid planner's defaults before grid_defaults.yaml and
# footprint_aggregation.yaml (lambda 5, gamma 0.95, top-15 footprint): pinned to what was run.
name: interplan_report
description: baselines, G2DP and G2DP-dagger (unguided and grid) on interplan, by scenario type
suites: [interplan]
modes: [nr, r]
failure_counts: true
by_type: true
baseline: G2DP unguided
variants:
  - {label: Log replay, planner: log_replay}
  - {label: IDM, planner: idm}
  - {label: Constant velocity, planner: constant_velocity}
  - {label: G2DP unguided, planner: unguided}
  - {label: G2DP grid, planner: grid, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
  - {label: G2DP-dagger unguided, planner: unguided, overrides: {model: dagger}}
  - {label: G2DP-dagger grid, planner: grid_dagger, overrides: {guidance.terms: [{name: grid, weight: 1.0, options: {aggregation: topk, k: 15, lattice_spacing: 0.0, inflation: 0.0}}], guidance.scale: 5.0, cost_volume.gamma: 0.95}}
