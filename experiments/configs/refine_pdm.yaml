# refiner: pdm, PDM-Closed / STR-style proposal scoring (refine/pdm_refiner.h): the sample, the
# sampled path at lateral offsets {-1, 0, 1} m and the route centreline, each x IDM at 5 speed
# fractions (21 proposals, as STR's refinement), simulated with the evaluation layer's LQR +
# bicycle against constant-velocity agents and scored with its metric functions. Offset paths
# are evasive: they win only for safety or > offset_min_gain m of progress (evasive_offsets).
refiner:
  type: pdm
  pdm:
    centerline_offsets: [0.0]
    sample_offsets: [-1.0, 0.0, 1.0]
    speed_fractions: [0.2, 0.4, 0.6, 0.8, 1.0]
    include_sample: true
    include_candidates: true
    horizon_steps: 30
    min_progress: 2.0      # m, nuPlan's progress threshold (PDM-Closed: 0.1)
    evasive_offsets: true  # false: PDM-Closed's plain argmax
    offset_min_gain: 1.5
    emergency_brake: true
    brake_time: 2.0
    brake_max_speed: 5.0
