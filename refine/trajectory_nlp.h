// The trajectory NLP shared by the Ipopt and NLopt refiners (solver-agnostic: plain arrays in,
// no solver headers). Variable / constraint blocks: refine/nlp_blocks.h.
//
// Dynamics (kinematic bicycle in path-curvature form, exact for constant a and kappa to second
// order in the heading change): with d_k = dt (v_k + dt a_k / 2) and phi_k = theta_k + kappa_k
// d_k/2,
//   x_{k+1} = x_k + d_k cos phi_k,   y_{k+1} = y_k + d_k sin phi_k,
//   theta_{k+1} = theta_k + kappa_k d_k,   v_{k+1} = v_k + dt a_k,
// and s_0 fixed to the current state (bounds lower = upper). Bounds: v in [v_min, v_max],
// a in [a_min, a_max], |kappa| <= min(kappa_max, tan(delta_max) / L); rows: |jerk| <= j_max,
// |kappa rate| <= kappa_rate_max, |v^2 kappa| <= a_lat_max, clearance rows >= 0.
//
// Objective, with r_k the reference (sample) poses and omega_k = v_k kappa_k:
//   J = sum_{k>=1} w_p |p_k - r_k|^2 + w_h (theta_k - theta^r_k)^2 + w_v (v_k - v^r_k)^2
//     + sum_k w_a a_k^2 + w_j jerk_k^2 + w_kr kaprate_k^2 + w_ya ((omega_k - omega_{k-1}) / dt)^2
//     + s_E sum_i w_i E_i(poses(x)),
// where E_i are the shared energy terms (core/energy.h) evaluated on the poses in the ego frame;
// their gradient w.r.t. (x, y, theta) per pose maps onto the state variables.
//
// Evaluate(x) computes value, gradient, constraints and Jacobian together once per distinct x and
// caches them (solvers call it from every callback; a repeated x costs a comparison). It also
// remembers the best feasible iterate seen, so a budget hit can return it.
#pragma once

#include <string>
#include <vector>

#include "core/agent.h"
#include "core/energy.h"
#include "core/trajectory.h"
#include "refine/clearance.h"
#include "refine/nlp_blocks.h"
#include "refine/refiner.h"

namespace g2dp {

struct TrajectoryNlpOptions {
  int max_poses = 31;  // horizon cap; a longer sample's tail follows the refined end rigidly
  // Objective weights.
  double position_weight = 1.0;
  // 30, not 1: nuPlan's LQR steers by the plan's headings, and a plan that trades the sample's
  // headings for smoothness left the road on the exit of right turns (the closed-loop scores:
  // docs/refinement.md, "Heading weight 30").
  double heading_weight = 30.0;
  double speed_weight = 0.0;
  double accel_weight = 0.01;
  double jerk_weight = 0.01;
  double curvature_rate_weight = 0.1;
  double yaw_accel_weight = 0.1;
  double energy_scale = 1.0;
  // Hard bounds.
  double min_speed = 0.0;
  double max_speed = 30.0;
  double min_accel = -5.0;
  double max_accel = 3.0;
  double max_jerk = 8.0;
  double max_curvature = 0.3;
  double max_curvature_rate = 0.5;
  double max_lateral_accel = 4.89;
  // Clearance constraints to constant-velocity agents.
  bool clearance = true;
  double clearance_margin = 0.2;
  double clearance_activation = 5.0;
  double clearance_range = 60.0;
  int ego_discs = 3;
  // Feasibility tolerance for accepting an iterate (max violation of bounds and rows).
  double feasibility_tol = 1e-4;
  // Also build a warm start from the previous step's result (RefineRequest::previous), shifted
  // to the current time and rolled out from the current state, and start from whichever of the
  // two has the lower objective (the MPC practice; the optimum is the same problem's).
  bool warm_start_previous = true;

  template <typename V>
  void Visit(V& v) {
    v("max_poses", max_poses, "most poses optimised (horizon cap)");
    v("position_weight", position_weight, "w_p: tracking of the sample's positions (1/m^2)");
    v("heading_weight", heading_weight, "w_h: tracking of the sample's headings (1/rad^2)");
    v("speed_weight", speed_weight, "w_v: tracking of the sample's speeds");
    v("accel_weight", accel_weight, "w_a: acceleration penalty");
    v("jerk_weight", jerk_weight, "w_j: jerk penalty");
    v("curvature_rate_weight", curvature_rate_weight, "w_kr: curvature-rate penalty");
    v("yaw_accel_weight", yaw_accel_weight, "w_ya: yaw-acceleration penalty");
    v("energy_scale", energy_scale, "s_E: scale of the shared energy terms");
    v("min_speed", min_speed, "m/s");
    v("max_speed", max_speed, "m/s");
    v("min_accel", min_accel, "m/s^2");
    v("max_accel", max_accel, "m/s^2");
    v("max_jerk", max_jerk, "m/s^3");
    v("max_curvature", max_curvature, "1/m (also capped by the steering limit)");
    v("max_curvature_rate", max_curvature_rate, "1/(m s)");
    v("max_lateral_accel", max_lateral_accel, "m/s^2 bound on v^2 kappa");
    v("clearance", clearance, "hard disc clearance rows to constant-velocity agents");
    v("clearance_margin", clearance_margin, "m added to the disc radii");
    v("clearance_activation", clearance_activation, "m: rows only near the reference");
    v("clearance_range", clearance_range, "m: agents farther from the ego are ignored");
    v("ego_discs", ego_discs, "discs covering the ego box");
    v("feasibility_tol", feasibility_tol, "max violation of an accepted iterate");
    v("warm_start_previous", warm_start_previous,
      "also try the previous step's result (shifted, rolled out) as the warm start");
  }
  bool IsValid(std::string* error) const;
};

// One refinement problem in the ego frame of the planning call.
struct NlpScene {
  Trajectory reference;  // ego frame, headings unwrapped, 2..max_poses poses
  double speed = 0.0;    // current state (pose 0 is the ego frame origin)
  double accel = 0.0;
  double curvature = 0.0;
  VehicleParameters vehicle;
  const WeightedSum* energy = nullptr;       // the shared terms; null for none
  std::vector<PredictedObstacle> obstacles;  // ego frame, for clearance rows
  // The previous step's result at the reference's pose times (ego frame; past its end it goes on
  // at its last speed and heading); empty when there is none or it is not used.
  Trajectory previous;
};

// Builds the scene of a request: sample in the ego frame (cut to max_poses, headings unwrapped),
// the current speed / acceleration / curvature, constant-velocity obstacles, and the previous
// result re-timed to the sample's poses (when warm_start_previous and the request has one).
NlpScene MakeNlpScene(const RefineRequest& request, const TrajectoryNlpOptions& options);

class TrajectoryNlp {
 public:
  TrajectoryNlp(const TrajectoryNlpOptions& options, NlpScene scene);

  const NlpLayout& layout() const { return layout_; }
  int num_variables() const { return layout_.num_variables; }
  int num_constraints() const { return layout_.num_constraints; }
  int jacobian_nonzeros() const { return static_cast<int>(jac_rows_.size()); }
  static constexpr double kInfinity = 1e20;

  const std::vector<double>& variable_lower() const { return x_lo_; }
  const std::vector<double>& variable_upper() const { return x_hi_; }
  const std::vector<double>& constraint_lower() const { return g_lo_; }
  const std::vector<double>& constraint_upper() const { return g_hi_; }
  const std::vector<int>& jacobian_rows() const { return jac_rows_; }
  const std::vector<int>& jacobian_cols() const { return jac_cols_; }
  // Warm start: the reference poses, speeds from them, controls from their differences (clamped);
  // or, when the scene has a previous result whose rollout (its controls from the current state)
  // has the lower merit J + kClearancePenalty * (worst clearance-row overlap), that rollout. Only
  // clearance counts against a start: the sample's dynamics residuals are an artefact of its
  // parametrisation, but a sample through an obstacle is a worse start than a clear previous
  // plan. warm_start() says which.
  static constexpr double kClearancePenalty = 100.0;  // per m^2 of disc-pair overlap
  const std::vector<double>& initial_guess() const { return x_init_; }
  const char* warm_start() const { return warm_start_; }

  // Evaluates everything at x unless x equals the cached point; false when non-finite.
  bool Evaluate(const double* x);
  // Forces re-evaluation at x (Ipopt's new_x = true).
  bool EvaluateNew(const double* x);
  double objective() const { return f_; }
  const std::vector<double>& gradient() const { return grad_; }
  const std::vector<double>& constraints() const { return g_; }
  const std::vector<double>& jacobian_values() const { return jac_; }
  int evaluations() const { return evaluations_; }

  // Lower triangle (row >= col) of the Lagrangian Hessian sigma d2J + sum_r lambda_r d2g_r,
  // analytic for every part except the energy terms, which contribute no curvature (they provide
  // first derivatives only). Structure fixed at setup; values computed at x (not cached).
  int hessian_nonzeros() const { return static_cast<int>(hess_rows_.size()); }
  const std::vector<int>& hessian_rows() const { return hess_rows_; }
  const std::vector<int>& hessian_cols() const { return hess_cols_; }
  void EvaluateHessian(const double* x, double sigma, const double* lambda, double* values);

  // Max violation of variable bounds and constraint rows at the cached point.
  double Violation() const;
  // Best (lowest objective) iterate with Violation() <= feasibility_tol; empty when none.
  const std::vector<double>& best_feasible() const { return best_x_; }
  double best_feasible_objective() const { return best_f_; }

  // Single shooting: overwrites states 1..N-1 of x by rolling the dynamics out from state 0 with
  // x's controls, so every dynamics row is 0 (up to round-off).
  void RolloutStates(double* x) const;
  // ds/du at the cached point (which must be rolled out): dense [4N x 2(N-1)], row-major, by the
  // forward recursion S_{k+1} = A_k S_k + B_k E_k with A_k = df/ds_k, B_k = df/du_k, S_0 = 0.
  void StateSensitivity(std::vector<double>* sensitivity) const;

  // Diagonal of the Gauss-Newton Hessian of the objective's quadratic terms in the controls at the
  // cached (rolled-out) point, for scaling the condensed problem:
  //   H_jj = 2 sum_k [w_p (S_xk,j^2 + S_yk,j^2) + w_h S_thk,j^2 + w_v S_vk,j^2] + the control
  //   terms' own diagonal (w_a, w_j / dt^2 for both jerks a_j enters, w_kr / dt^2 likewise,
  //   w_ya v_j^2 / dt^2), with `sensitivity` = StateSensitivity(). Energy terms are left out.
  std::vector<double> ControlCurvature(const std::vector<double>& sensitivity) const;

  // Ego-frame poses of x (N poses, dt of the reference).
  Trajectory ToTrajectory(const double* x) const;
  const NlpScene& scene() const { return scene_; }

 private:
  void SetupBounds();
  void SetupJacobianStructure();
  void SetupInitialGuess();
  // The guess from `poses` (states) and `speeds` (speeds[0] unused: v_0 is the current speed),
  // controls from their differences (clamped).
  std::vector<double> GuessFrom(const Trajectory& poses, const std::vector<double>& speeds) const;
  // J + kClearancePenalty * max(0, -clearance rows) at the cached point.
  double WarmStartMerit() const;
  void AddObjectiveTerms(const double* x);
  bool AddEnergies(const double* x);
  void FillConstraints(const double* x);
  void FillDynamics(const double* x, int k, double* jac);
  void SetupHessianStructure();
  // Emits every Hessian entry in a fixed order through add(i, j, value) (see
  // trajectory_nlp_hessian.cc).
  template <typename Add>
  void VisitHessian(const double* x, double sigma, const double* lambda, Add&& add) const;

  TrajectoryNlpOptions options_;
  NlpScene scene_;
  NlpLayout layout_;
  std::vector<ClearanceRow> clearance_;
  double dt_ = 0.1;
  std::vector<double> ref_speeds_;
  std::vector<double> x_lo_, x_hi_, g_lo_, g_hi_, x_init_;
  const char* warm_start_ = "sample";
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<int> hess_slot_;  // per VisitHessian call in order: index into the values
  // Cache of the last evaluation.
  std::vector<double> x_cached_;
  bool cached_ok_ = false;
  double f_ = 0.0;
  std::vector<double> grad_, g_, jac_;
  int evaluations_ = 0;
  std::vector<double> best_x_;
  double best_f_ = 0.0;
  // Scratch for energy evaluation.
  Trajectory poses_;
  TrajectoryGradient energy_grad_;
};

}  // namespace g2dp
