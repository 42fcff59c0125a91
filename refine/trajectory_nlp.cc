// The shared trajectory NLP: setup of bounds / structure / warm start, and the cached evaluation
// of objective, gradient, constraints and Jacobian (see trajectory_nlp.h for the maths).
#include "refine/trajectory_nlp.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace g2dp {
namespace {

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

double Excess(double v, double lo, double hi) { return std::max({0.0, lo - v, v - hi}); }

// `previous` at the pose times of `reference`, headings unwrapped; past its last pose it goes on
// at its last speed along its last heading.
Trajectory Retimed(const Trajectory& previous, const Trajectory& reference) {
  Trajectory out = reference;
  const double end_time = previous.start_time + previous.duration();
  const int n = previous.size();
  const Vec2 last_step = previous.poses[n - 1].position() - previous.poses[n - 2].position();
  const double end_speed = last_step.norm() / previous.dt;
  for (int k = 0; k < out.size(); ++k) {
    const double t = reference.start_time + k * reference.dt;
    Pose2 p = previous.PoseAtTime(t);
    if (t > end_time) p = AdvanceAlongHeading(previous.poses.back(), end_speed * (t - end_time));
    if (k > 0)
      p.heading = out.poses[k - 1].heading + WrapAngle(p.heading - out.poses[k - 1].heading);
    out.poses[k] = p;
  }
  return out;
}

}  // namespace

bool TrajectoryNlpOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (max_poses < 2) return fail("max_poses must be >= 2");
  if (!(min_speed <= max_speed)) return fail("min_speed must be <= max_speed");
  if (!(min_accel <= 0.0 && max_accel >= 0.0)) return fail("need min_accel <= 0 <= max_accel");
  if (!(max_jerk > 0.0 && max_curvature > 0.0 && max_curvature_rate > 0.0 &&
        max_lateral_accel > 0.0)) {
    return fail("max_jerk, max_curvature, max_curvature_rate, max_lateral_accel must be > 0");
  }
  for (double w : {position_weight, heading_weight, speed_weight, accel_weight, jerk_weight,
                   curvature_rate_weight, yaw_accel_weight, energy_scale}) {
    if (!(w >= 0.0)) return fail("objective weights and energy_scale must be >= 0");
  }
  if (ego_discs < 1) return fail("ego_discs must be >= 1");
  if (!(feasibility_tol > 0.0)) return fail("feasibility_tol must be > 0");
  return true;
}

NlpScene MakeNlpScene(const RefineRequest& request, const TrajectoryNlpOptions& options) {
  NlpScene scene;
  const PlannerInput& input = *request.input;
  const Pose2& origin = input.ego.pose;
  scene.vehicle = input.vehicle ? *input.vehicle : VehicleParameters{};
  scene.reference = request.sample->InFrame(origin);
  if (scene.reference.size() > options.max_poses) scene.reference.poses.resize(options.max_poses);
  for (int k = 1; k < scene.reference.size(); ++k) {
    Pose2& p = scene.reference.poses[k];
    p.heading = scene.reference.poses[k - 1].heading +
                WrapAngle(p.heading - scene.reference.poses[k - 1].heading);
  }
  scene.speed = input.ego.vx;
  scene.accel = input.ego.ax;
  scene.curvature = std::tan(input.ego.steering_angle) / scene.vehicle.wheel_base;
  scene.energy = request.energy;
  if (options.clearance) {
    scene.obstacles = PredictConstantVelocity(input, origin, scene.reference.size(),
                                              scene.reference.dt, options.clearance_range);
  }
  if (options.warm_start_previous && request.previous && request.previous->size() >= 2) {
    scene.previous = Retimed(request.previous->InFrame(origin), scene.reference);
  }
  return scene;
}

TrajectoryNlp::TrajectoryNlp(const TrajectoryNlpOptions& options, NlpScene scene)
    : options_(options), scene_(std::move(scene)) {
  assert(scene_.reference.size() >= 2);
  dt_ = scene_.reference.dt;
  if (options_.clearance) {
    ClearanceOptions c;
    c.ego_discs = options_.ego_discs;
    c.margin = options_.clearance_margin;
    c.activation = options_.clearance_activation;
    clearance_ = BuildClearanceRows(scene_.reference, scene_.vehicle, scene_.obstacles, c);
  }
  layout_ = NlpLayout::Make(scene_.reference.size(), static_cast<int>(clearance_.size()));
  ref_speeds_ = scene_.reference.Speeds();
  ref_speeds_[0] = scene_.speed;
  SetupBounds();
  SetupJacobianStructure();
  SetupHessianStructure();
  grad_.assign(num_variables(), 0.0);
  g_.assign(num_constraints(), 0.0);
  jac_.assign(jacobian_nonzeros(), 0.0);
  poses_ = scene_.reference;
  SetupInitialGuess();
}

void TrajectoryNlp::SetupBounds() {
  const NlpLayout& l = layout_;
  const double inf = kInfinity;
  const double kappa_max =
      std::min(options_.max_curvature,
               std::tan(scene_.vehicle.max_steering_angle) / scene_.vehicle.wheel_base);
  x_lo_.assign(l.num_variables, -inf);
  x_hi_.assign(l.num_variables, inf);
  for (int k = 0; k < l.num_poses; ++k) {
    x_lo_[l.V(k)] = options_.min_speed;
    x_hi_[l.V(k)] = options_.max_speed;
  }
  const double s0[4] = {0.0, 0.0, 0.0, scene_.speed};
  for (int i = 0; i < 4; ++i) x_lo_[l.X(0) + i] = x_hi_[l.X(0) + i] = s0[i];
  for (int k = 0; k < l.intervals(); ++k) {
    x_lo_[l.A(k)] = options_.min_accel;
    x_hi_[l.A(k)] = options_.max_accel;
    x_lo_[l.Kappa(k)] = -kappa_max;
    x_hi_[l.Kappa(k)] = kappa_max;
  }
  scene_.accel = Clamp(scene_.accel, options_.min_accel, options_.max_accel);
  scene_.curvature = Clamp(scene_.curvature, -kappa_max, kappa_max);

  g_lo_.assign(l.num_constraints, 0.0);
  g_hi_.assign(l.num_constraints, 0.0);
  for (int k = 0; k < l.intervals(); ++k) {
    g_lo_[l.jerk_offset + k] = -options_.max_jerk;
    g_hi_[l.jerk_offset + k] = options_.max_jerk;
    g_lo_[l.curvature_rate_offset + k] = -options_.max_curvature_rate;
    g_hi_[l.curvature_rate_offset + k] = options_.max_curvature_rate;
    g_lo_[l.lateral_accel_offset + k] = -options_.max_lateral_accel;
    g_hi_[l.lateral_accel_offset + k] = options_.max_lateral_accel;
  }
  for (int r = 0; r < l.num_clearance; ++r) g_hi_[l.clearance_offset + r] = inf;
}

void TrajectoryNlp::SetupJacobianStructure() {
  const NlpLayout& l = layout_;
  auto add = [this](int row, std::initializer_list<int> cols) {
    for (int c : cols) {
      jac_rows_.push_back(row);
      jac_cols_.push_back(c);
    }
  };
  for (int k = 0; k < l.intervals(); ++k) {
    const int r = l.dynamics_offset + 4 * k;
    add(r, {l.X(k), l.Theta(k), l.V(k), l.A(k), l.Kappa(k), l.X(k + 1)});
    add(r + 1, {l.Y(k), l.Theta(k), l.V(k), l.A(k), l.Kappa(k), l.Y(k + 1)});
    add(r + 2, {l.Theta(k), l.V(k), l.A(k), l.Kappa(k), l.Theta(k + 1)});
    add(r + 3, {l.V(k), l.A(k), l.V(k + 1)});
  }
  for (int k = 0; k < l.intervals(); ++k) {
    if (k == 0) {
      add(l.jerk_offset, {l.A(0)});
    } else {
      add(l.jerk_offset + k, {l.A(k - 1), l.A(k)});
    }
  }
  for (int k = 0; k < l.intervals(); ++k) {
    if (k == 0) {
      add(l.curvature_rate_offset, {l.Kappa(0)});
    } else {
      add(l.curvature_rate_offset + k, {l.Kappa(k - 1), l.Kappa(k)});
    }
  }
  for (int k = 0; k < l.intervals(); ++k) add(l.lateral_accel_offset + k, {l.V(k), l.Kappa(k)});
  for (int r = 0; r < l.num_clearance; ++r) {
    const int p = clearance_[r].pose;
    add(l.clearance_offset + r, {l.X(p), l.Y(p), l.Theta(p)});
  }
}

std::vector<double> TrajectoryNlp::GuessFrom(const Trajectory& poses,
                                             const std::vector<double>& speeds) const {
  const NlpLayout& l = layout_;
  std::vector<double> x(l.num_variables, 0.0);
  x[l.V(0)] = scene_.speed;
  for (int k = 1; k < l.num_poses; ++k) {
    const Pose2& p = poses.poses[k];
    x[l.X(k)] = p.x;
    x[l.Y(k)] = p.y;
    x[l.Theta(k)] = p.heading;
    x[l.V(k)] = Clamp(speeds[k], x_lo_[l.V(k)], x_hi_[l.V(k)]);
  }
  for (int k = 0; k < l.intervals(); ++k) {
    const double a = (x[l.V(k + 1)] - x[l.V(k)]) / dt_;
    const double dx = x[l.X(k + 1)] - x[l.X(k)];
    const double dy = x[l.Y(k + 1)] - x[l.Y(k)];
    const double dist = std::hypot(dx, dy);
    const double dtheta = x[l.Theta(k + 1)] - x[l.Theta(k)];
    const double kappa = dist > 0.05 ? dtheta / dist : 0.0;
    x[l.A(k)] = Clamp(a, x_lo_[l.A(k)], x_hi_[l.A(k)]);
    x[l.Kappa(k)] = Clamp(kappa, x_lo_[l.Kappa(k)], x_hi_[l.Kappa(k)]);
  }
  return x;
}

void TrajectoryNlp::SetupInitialGuess() {
  x_init_ = GuessFrom(scene_.reference, ref_speeds_);
  if (scene_.previous.size() != scene_.reference.size()) return;
  std::vector<double> rollout = GuessFrom(scene_.previous, scene_.previous.Speeds());
  RolloutStates(rollout.data());
  if (!Evaluate(x_init_.data())) return;
  const double sample_merit = WarmStartMerit();
  if (Evaluate(rollout.data()) && WarmStartMerit() < sample_merit) {
    x_init_ = std::move(rollout);
    warm_start_ = "previous";
  }
}

double TrajectoryNlp::WarmStartMerit() const {
  double overlap = 0.0;
  for (int r = 0; r < layout_.num_clearance; ++r) {
    overlap = std::max(overlap, -g_[layout_.clearance_offset + r]);
  }
  return f_ + kClearancePenalty * overlap;
}

bool TrajectoryNlp::Evaluate(const double* x) {
  if (!x_cached_.empty() &&
      std::memcmp(x, x_cached_.data(), sizeof(double) * x_cached_.size()) == 0) {
    return cached_ok_;
  }
  return EvaluateNew(x);
}

bool TrajectoryNlp::EvaluateNew(const double* x) {
  x_cached_.assign(x, x + num_variables());
  ++evaluations_;
  f_ = 0.0;
  std::fill(grad_.begin(), grad_.end(), 0.0);
  AddObjectiveTerms(x);
  cached_ok_ = AddEnergies(x);
  FillConstraints(x);
  if (cached_ok_) {
    cached_ok_ = std::isfinite(f_);
    for (double v : g_) cached_ok_ = cached_ok_ && std::isfinite(v);
  }
  if (cached_ok_ && Violation() <= options_.feasibility_tol && (best_x_.empty() || f_ < best_f_)) {
    best_x_ = x_cached_;
    best_f_ = f_;
  }
  return cached_ok_;
}

void TrajectoryNlp::AddObjectiveTerms(const double* x) {
  const NlpLayout& l = layout_;
  const TrajectoryNlpOptions& o = options_;
  for (int k = 1; k < l.num_poses; ++k) {
    const Pose2& r = scene_.reference.poses[k];
    const double ex = x[l.X(k)] - r.x, ey = x[l.Y(k)] - r.y;
    const double eh = x[l.Theta(k)] - r.heading, ev = x[l.V(k)] - ref_speeds_[k];
    f_ += o.position_weight * (ex * ex + ey * ey) + o.heading_weight * eh * eh +
          o.speed_weight * ev * ev;
    grad_[l.X(k)] += 2.0 * o.position_weight * ex;
    grad_[l.Y(k)] += 2.0 * o.position_weight * ey;
    grad_[l.Theta(k)] += 2.0 * o.heading_weight * eh;
    grad_[l.V(k)] += 2.0 * o.speed_weight * ev;
  }
  double omega_prev = scene_.speed * scene_.curvature;
  for (int k = 0; k < l.intervals(); ++k) {
    const double a = x[l.A(k)], kappa = x[l.Kappa(k)], v = x[l.V(k)];
    const double a_prev = k == 0 ? scene_.accel : x[l.A(k - 1)];
    const double kappa_prev = k == 0 ? scene_.curvature : x[l.Kappa(k - 1)];
    const double jerk = (a - a_prev) / dt_, kappa_rate = (kappa - kappa_prev) / dt_;
    const double omega = v * kappa, yaw_accel = (omega - omega_prev) / dt_;
    f_ += o.accel_weight * a * a + o.jerk_weight * jerk * jerk +
          o.curvature_rate_weight * kappa_rate * kappa_rate +
          o.yaw_accel_weight * yaw_accel * yaw_accel;
    grad_[l.A(k)] += 2.0 * o.accel_weight * a + 2.0 * o.jerk_weight * jerk / dt_;
    grad_[l.Kappa(k)] += 2.0 * o.curvature_rate_weight * kappa_rate / dt_;
    if (k > 0) {
      grad_[l.A(k - 1)] -= 2.0 * o.jerk_weight * jerk / dt_;
      grad_[l.Kappa(k - 1)] -= 2.0 * o.curvature_rate_weight * kappa_rate / dt_;
    }
    const double dya = 2.0 * o.yaw_accel_weight * yaw_accel / dt_;
    grad_[l.V(k)] += dya * kappa;
    grad_[l.Kappa(k)] += dya * v;
    if (k > 0) {
      grad_[l.V(k - 1)] -= dya * x[l.Kappa(k - 1)];
      grad_[l.Kappa(k - 1)] -= dya * x[l.V(k - 1)];
    }
    omega_prev = omega;
  }
}

bool TrajectoryNlp::AddEnergies(const double* x) {
  if (scene_.energy == nullptr || scene_.energy->empty() || options_.energy_scale == 0.0) {
    return true;
  }
  const NlpLayout& l = layout_;
  for (int k = 0; k < l.num_poses; ++k) {
    poses_.poses[k] = Pose2{x[l.X(k)], x[l.Y(k)], x[l.Theta(k)]};
  }
  double value = 0.0;
  if (!scene_.energy->Evaluate(poses_, &value, &energy_grad_)) return false;
  const double w = options_.energy_scale;
  f_ += w * value;
  for (int k = 1; k < l.num_poses; ++k) {
    grad_[l.X(k)] += w * energy_grad_(k, 0);
    grad_[l.Y(k)] += w * energy_grad_(k, 1);
    grad_[l.Theta(k)] += w * energy_grad_(k, 2);
  }
  return true;
}

void TrajectoryNlp::FillDynamics(const double* x, int k, double* jac) {
  const NlpLayout& l = layout_;
  const double theta = x[l.Theta(k)], v = x[l.V(k)], a = x[l.A(k)], kappa = x[l.Kappa(k)];
  const double d = dt_ * (v + 0.5 * dt_ * a);
  const double phi = theta + 0.5 * kappa * d;
  const double c = std::cos(phi), s = std::sin(phi);
  double* g = &g_[l.dynamics_offset + 4 * k];
  g[0] = x[l.X(k + 1)] - (x[l.X(k)] + d * c);
  g[1] = x[l.Y(k + 1)] - (x[l.Y(k)] + d * s);
  g[2] = x[l.Theta(k + 1)] - (theta + kappa * d);
  g[3] = x[l.V(k + 1)] - (v + dt_ * a);
  // d(d)/dv = dt, d(d)/da = dt^2 / 2; d(phi)/d(.) = 1, kappa dt / 2, kappa dt^2 / 4, d / 2.
  const double dd_dv = dt_, dd_da = 0.5 * dt_ * dt_;
  const double dphi_dv = 0.5 * kappa * dd_dv, dphi_da = 0.5 * kappa * dd_da, dphi_dk = 0.5 * d;
  // Row x: x_k, theta_k, v_k, a_k, kappa_k, x_{k+1}.
  const double jx[6] = {
      -1.0, d * s, -(dd_dv * c - d * s * dphi_dv), -(dd_da * c - d * s * dphi_da), d * s * dphi_dk,
      1.0};
  const double jy[6] = {-1.0,
                        -d * c,
                        -(dd_dv * s + d * c * dphi_dv),
                        -(dd_da * s + d * c * dphi_da),
                        -d * c * dphi_dk,
                        1.0};
  const double jt[5] = {-1.0, -kappa * dd_dv, -kappa * dd_da, -d, 1.0};
  const double jv[3] = {-1.0, -dt_, 1.0};
  std::copy(jx, jx + 6, jac);
  std::copy(jy, jy + 6, jac + 6);
  std::copy(jt, jt + 5, jac + 12);
  std::copy(jv, jv + 3, jac + 17);
}

void TrajectoryNlp::FillConstraints(const double* x) {
  const NlpLayout& l = layout_;
  double* jac = jac_.data();
  for (int k = 0; k < l.intervals(); ++k, jac += 20) FillDynamics(x, k, jac);
  for (int pass = 0; pass < 2; ++pass) {
    const int offset = pass == 0 ? l.jerk_offset : l.curvature_rate_offset;
    const double initial = pass == 0 ? scene_.accel : scene_.curvature;
    for (int k = 0; k < l.intervals(); ++k) {
      const int now = pass == 0 ? l.A(k) : l.Kappa(k);
      const double prev = k == 0 ? initial : x[pass == 0 ? l.A(k - 1) : l.Kappa(k - 1)];
      g_[offset + k] = (x[now] - prev) / dt_;
      if (k > 0) *jac++ = -1.0 / dt_;
      *jac++ = 1.0 / dt_;
    }
  }
  for (int k = 0; k < l.intervals(); ++k) {
    const double v = x[l.V(k)], kappa = x[l.Kappa(k)];
    g_[l.lateral_accel_offset + k] = v * v * kappa;
    *jac++ = 2.0 * v * kappa;
    *jac++ = v * v;
  }
  for (int r = 0; r < l.num_clearance; ++r) {
    const int p = clearance_[r].pose;
    const Pose2 pose{x[l.X(p)], x[l.Y(p)], x[l.Theta(p)]};
    g_[l.clearance_offset + r] = ClearanceValue(clearance_[r], pose, jac);
    jac += 3;
  }
  assert(jac == jac_.data() + jac_.size());
}

double TrajectoryNlp::Violation() const {
  double worst = 0.0;
  for (int i = 0; i < num_variables(); ++i) {
    worst = std::max(worst, Excess(x_cached_[i], x_lo_[i], x_hi_[i]));
  }
  for (int i = 0; i < num_constraints(); ++i) {
    worst = std::max(worst, Excess(g_[i], g_lo_[i], g_hi_[i]));
  }
  return worst;
}

void TrajectoryNlp::RolloutStates(double* x) const {
  const NlpLayout& l = layout_;
  for (int k = 0; k < l.intervals(); ++k) {
    const double theta = x[l.Theta(k)], v = x[l.V(k)], a = x[l.A(k)], kappa = x[l.Kappa(k)];
    const double d = dt_ * (v + 0.5 * dt_ * a);
    const double phi = theta + 0.5 * kappa * d;
    x[l.X(k + 1)] = x[l.X(k)] + d * std::cos(phi);
    x[l.Y(k + 1)] = x[l.Y(k)] + d * std::sin(phi);
    x[l.Theta(k + 1)] = theta + kappa * d;
    x[l.V(k + 1)] = v + dt_ * a;
  }
}

void TrajectoryNlp::StateSensitivity(std::vector<double>* sensitivity) const {
  const NlpLayout& l = layout_;
  const int nu = 2 * l.intervals();
  std::vector<double>& S = *sensitivity;
  S.assign(static_cast<size_t>(4) * l.num_poses * nu, 0.0);
  for (int k = 0; k < l.intervals(); ++k) {
    const double* j = &jac_[20 * k];  // rows x, y, theta, v of interval k (FillDynamics order)
    // A = -d(row)/ds_k, B = -d(row)/du_k; cols x, y, theta, v and a, kappa.
    const double A[4][4] = {{1.0, 0.0, -j[1], -j[2]},
                            {0.0, 1.0, -j[7], -j[8]},
                            {0.0, 0.0, 1.0, -j[13]},
                            {0.0, 0.0, 0.0, 1.0}};
    const double B[4][2] = {{-j[3], -j[4]}, {-j[9], -j[10]}, {-j[14], -j[15]}, {-j[18], 0.0}};
    const double* sk = &S[static_cast<size_t>(4) * k * nu];
    double* sn = &S[static_cast<size_t>(4) * (k + 1) * nu];
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 2 * k; ++c) {
        double sum = 0.0;
        for (int q = 0; q < 4; ++q) sum += A[r][q] * sk[q * nu + c];
        sn[r * nu + c] = sum;
      }
      sn[r * nu + 2 * k] = B[r][0];
      sn[r * nu + 2 * k + 1] = B[r][1];
    }
  }
}

std::vector<double> TrajectoryNlp::ControlCurvature(const std::vector<double>& sensitivity) const {
  const NlpLayout& l = layout_;
  const TrajectoryNlpOptions& o = options_;
  const int nu = 2 * l.intervals();
  std::vector<double> h(nu, 0.0);
  const double w_state[4] = {o.position_weight, o.position_weight, o.heading_weight,
                             o.speed_weight};
  for (int k = 1; k < l.num_poses; ++k) {
    for (int d = 0; d < 4; ++d) {
      const double* row = &sensitivity[static_cast<size_t>(4 * k + d) * nu];
      for (int j = 0; j < nu; ++j) h[j] += 2.0 * w_state[d] * row[j] * row[j];
    }
  }
  const double inv_dt2 = 1.0 / (dt_ * dt_);
  for (int k = 0; k < l.intervals(); ++k) {
    const double uses = k + 1 < l.intervals() ? 2.0 : 1.0;  // rate rows k and k + 1
    const double v = x_cached_.empty() ? scene_.speed : x_cached_[l.V(k)];
    h[2 * k] += 2.0 * (o.accel_weight + uses * o.jerk_weight * inv_dt2);
    h[2 * k + 1] += 2.0 * uses * (o.curvature_rate_weight + o.yaw_accel_weight * v * v) * inv_dt2;
  }
  return h;
}

Trajectory TrajectoryNlp::ToTrajectory(const double* x) const {
  Trajectory out;
  out.dt = scene_.reference.dt;
  out.start_time = scene_.reference.start_time;
  out.poses.resize(layout_.num_poses);
  for (int k = 0; k < layout_.num_poses; ++k) {
    out.poses[k] = Pose2{x[layout_.X(k)], x[layout_.Y(k)], x[layout_.Theta(k)]};
  }
  return out;
}

}  // namespace g2dp
