# refiner: ipopt, the trajectory NLP (refine/trajectory_nlp.h) solved by Ipopt. Parsed by
# CreateRefiner (refine/refiner.h): `type` picks the refiner, `ipopt` holds IpoptRefinerOptions.
# Override from the command line, e.g. refiner.ipopt.max_time_ms=30 refiner.ipopt.nlp.clearance=false
# refiner.ipopt.derivative_test=first-order (Ipopt's derivative checker; errors land in the summary).
refiner:
  type: ipopt
  ipopt:
    max_iter: 100
    max_time_ms: 50.0
    hessian: analytic       # exact except the energy terms' curvature; or limited-memory
    mu_strategy: monotone
    mu_init: 1.0e-2
    derivative_test: none
    print_level: 0
    nlp:
      max_poses: 31
      position_weight: 1.0
      heading_weight: 1.0
      jerk_weight: 0.01
      yaw_accel_weight: 0.1
      energy_scale: 1.0
      min_accel: -5.0
      max_accel: 3.0
      max_jerk: 8.0
      max_curvature: 0.3
      max_lateral_accel: 4.89
      clearance: true
      clearance_margin: 0.2
