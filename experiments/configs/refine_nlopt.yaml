# refiner: nlopt, the same trajectory NLP as refine_ipopt.yaml in condensed (single-shooting)
# form through NLopt, for the solver comparison (objective reached, constraint violation, time).
# algorithm: slsqp (constraints) | lbfgs_penalty (quadratic penalty, penalty_rounds rounds).
refiner:
  type: nlopt
  nlopt:
    algorithm: slsqp
    max_eval: 300
    max_time_ms: 50.0
    # none: max_eval alone stops the solver, so results are the same on every machine and under
    # any load (the benchmark setting). The real-time option: wall (the steady clock, what a
    # 10 Hz planner has) or thread_cpu (this thread's CPU time), each with max_time_ms; the
    # summary of every refine call names the budget it ran under.
    budget_clock: none
    penalty_initial: 100.0
    penalty_growth: 10.0
    penalty_rounds: 4
    nlp:
      max_poses: 31
      clearance: true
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
