# refiner: ipopt, the trajectory NLP (refine/trajectory_nlp.h) solved by Ipopt. Parsed by
# CreateRefiner (refine/refiner.h): `type` picks the refiner, `ipopt` holds IpoptRefinerOptions.
# Override from the command line, e.g. refiner.ipopt.max_iter=50 refiner.ipopt.nlp.clearance=false
# refiner.ipopt.derivative_test=first-order (Ipopt's derivative checker; errors land in the summary).
refiner:
  type: ipopt
  ipopt:
    max_iter: 100
    max_time_ms: 50.0
    # none: max_iter alone stops the solver, so results are the same on every machine and under
    # any load (the benchmark setting). The real-time option: wall (the steady clock, what a
    # 10 Hz planner has) or thread_cpu (this thread's CPU time), each with max_time_ms; the
    # summary of every refine call names the budget it ran under.
    budget_clock: none
    hessian: analytic       # exact except the energy terms' curvature; or limited-memory
    mu_strategy: monotone
    mu_init: 1.0e-2
    derivative_test: none
    print_level: 0
    nlp:
      max_poses: 31
      position_weight: 1.0
      heading_weight: 30.0    # the LQR steers by the headings: see trajectory_nlp.h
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
  # The objective's shared energy terms (guidance/energy_registry.h), built for every planning
  # call from the planner's planning context (experiments/assembly/planning_context.h). A grid
  # term reads the cost volume of the planner's occupancy predictor, e.g.
  #   --planner grid 'refiner.energy.terms=[{name: grid}, {name: drivable_area, weight: 10}]'
  #   --planner unguided planner.occupancy=constant_velocity 'refiner.energy.terms=[{name: grid}]'
  # (around a planner without a context, e.g. idm, refiner.energy.occupancy sets its own).
  energy:
    terms:
      # 10, not 1: the clearance rows are hard and this term soft, and at weight 1 the solution
      # cleared predicted agents by leaving the road (the closed-loop scores of both weights:
      # docs/refinement.md, "Drivable-area weight 10").
      - {name: drivable_area, weight: 10.0}
