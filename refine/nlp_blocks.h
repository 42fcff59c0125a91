// The decision-variable and constraint blocks of the trajectory NLP, named once here and resolved
// to index offsets once at setup (NlpLayout), never by string lookup per evaluation.
//
// Variables, N poses, N - 1 intervals:
//   state   [N x 4]      s_k = (x_k, y_k, theta_k, v_k)   rear axle, ego frame, v along heading
//   control [(N-1) x 2]  u_k = (a_k, kappa_k)             acceleration, path curvature
// Constraint rows:
//   dynamics        [(N-1) x 4]  s_{k+1} - f(s_k, u_k) = 0
//   jerk            [N-1]        (a_k - a_{k-1}) / dt, a_{-1} = current acceleration
//   curvature_rate  [N-1]        (kappa_k - kappa_{k-1}) / dt, kappa_{-1} = current curvature
//   lateral_accel   [N-1]        v_k^2 kappa_k
//   clearance       [M]          |c_e - c_a|^2 - (r_e + r_a + margin)^2 >= 0 per disc pair
#pragma once

#include <string_view>

namespace g2dp {
namespace nlp_block {

constexpr std::string_view kState = "state";
constexpr std::string_view kControl = "control";
constexpr std::string_view kDynamics = "dynamics";
constexpr std::string_view kJerk = "jerk";
constexpr std::string_view kCurvatureRate = "curvature_rate";
constexpr std::string_view kLateralAccel = "lateral_accel";
constexpr std::string_view kClearance = "clearance";

constexpr int kStateDim = 4;    // x, y, theta, v
constexpr int kControlDim = 2;  // a, kappa

}  // namespace nlp_block

// Offsets of every block in the variable vector and in the constraint vector.
struct NlpLayout {
  int num_poses = 0;
  int state_offset = 0;
  int control_offset = 0;
  int num_variables = 0;

  int dynamics_offset = 0;
  int jerk_offset = 0;
  int curvature_rate_offset = 0;
  int lateral_accel_offset = 0;
  int clearance_offset = 0;
  int num_clearance = 0;
  int num_constraints = 0;

  // Resolves the offsets for `num_poses` poses and `num_clearance` clearance rows.
  static NlpLayout Make(int num_poses, int num_clearance) {
    NlpLayout l;
    l.num_poses = num_poses;
    const int intervals = num_poses - 1;
    l.state_offset = 0;
    l.control_offset = num_poses * nlp_block::kStateDim;
    l.num_variables = l.control_offset + intervals * nlp_block::kControlDim;
    l.dynamics_offset = 0;
    l.jerk_offset = intervals * nlp_block::kStateDim;
    l.curvature_rate_offset = l.jerk_offset + intervals;
    l.lateral_accel_offset = l.curvature_rate_offset + intervals;
    l.clearance_offset = l.lateral_accel_offset + intervals;
    l.num_clearance = num_clearance;
    l.num_constraints = l.clearance_offset + num_clearance;
    return l;
  }

  int intervals() const { return num_poses - 1; }
  int X(int k) const { return state_offset + nlp_block::kStateDim * k; }
  int Y(int k) const { return X(k) + 1; }
  int Theta(int k) const { return X(k) + 2; }
  int V(int k) const { return X(k) + 3; }
  int A(int k) const { return control_offset + nlp_block::kControlDim * k; }
  int Kappa(int k) const { return A(k) + 1; }
};

}  // namespace g2dp
