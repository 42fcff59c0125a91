# refiner: nlopt, the same trajectory NLP as refine_ipopt.yaml in condensed (single-shooting)
# form through NLopt, for the solver comparison (objective reached, constraint violation, time).
# algorithm: slsqp (constraints) | lbfgs_penalty (quadratic penalty, penalty_rounds rounds).
refiner:
  type: nlopt
  nlopt:
    algorithm: slsqp
    max_eval: 300
    max_time_ms: 50.0
    penalty_initial: 100.0
    penalty_growth: 10.0
    penalty_rounds: 4
    nlp:
      max_poses: 31
      clearance: true
