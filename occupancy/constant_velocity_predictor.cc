#include "occupancy/constant_velocity_predictor.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

constexpr double kPhiRange = 6.0;
constexpr int kPhiSamples = 4096;
constexpr double kExtentSigmas = 3.5;

}  // namespace

bool ConstantVelocityOptions::IsValid(std::string* error) const {
  if (!grid.IsValid(error)) return false;
  std::ostringstream why;
  if (!(sigma0 > 0.0)) {
    why << "sigma0 must be > 0, got " << sigma0;
  } else if (!(growth_lon >= 0.0 && growth_lat >= 0.0 && growth_speed >= 0.0)) {
    why << "growth rates must be >= 0";
  } else if (!(max_yaw_rate >= 0.0)) {
    why << "max_yaw_rate must be >= 0, got " << max_yaw_rate;
  } else if (!(yaw_rate_window > 0.0 && history_dt > 0.0)) {
    why << "yaw_rate_window and history_dt must be > 0";
  } else if (!(min_speed >= 0.0)) {
    why << "min_speed must be >= 0, got " << min_speed;
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

ConstantVelocityPredictor::ConstantVelocityPredictor(ConstantVelocityOptions options)
    : options_(options) {
  std::string error;
  if (!options_.IsValid(&error))
    throw std::invalid_argument("constant_velocity predictor: " + error);
  phi_table_.resize(kPhiSamples + 1);
  for (int k = 0; k <= kPhiSamples; ++k) {
    const double z = -kPhiRange + 2.0 * kPhiRange * k / kPhiSamples;
    phi_table_[k] = static_cast<float>(0.5 * std::erfc(-z / std::sqrt(2.0)));
  }
}

ConstantVelocityPredictor::Motion ConstantVelocityPredictor::MotionOf(const ObservedAgent& agent,
                                                                      const Pose2& ego) const {
  const AgentState& now = agent.current();
  const Pose2 local = ToLocal(ego, Pose2{now.x, now.y, now.heading});
  const double c = std::cos(ego.heading), s = std::sin(ego.heading);
  const double vx = c * now.vx + s * now.vy, vy = -s * now.vx + c * now.vy;
  Motion m{local.x,
           local.y,
           local.heading,
           std::atan2(vy, vx),
           std::hypot(vx, vy),
           0.0,
           0.5 * agent.length,
           0.5 * agent.width,
           agent.type == AgentType::kStaticObject};
  if (agent.type == AgentType::kStaticObject || m.speed < options_.min_speed) {
    m.speed = 0.0;
    return m;
  }
  const int back =
      std::max(1, static_cast<int>(std::lround(options_.yaw_rate_window / options_.history_dt)));
  const int n = static_cast<int>(agent.history.size());
  for (int k = std::min(back, n - 1); k >= 1; --k) {
    const AgentState& past = agent.history[n - 1 - k];
    if (!past.valid) continue;
    const double rate = WrapAngle(now.heading - past.heading) / (k * options_.history_dt);
    m.yaw_rate = std::clamp(rate, -options_.max_yaw_rate, options_.max_yaw_rate);
    break;
  }
  return m;
}

void ConstantVelocityPredictor::Accumulate(const Motion& m, double t, float* free_slice) const {
  const GridSpec& g = options_.grid.grid;
  double cx = m.x, cy = m.y;
  if (std::abs(m.yaw_rate) < 1e-3) {
    cx += m.speed * t * std::cos(m.course);
    cy += m.speed * t * std::sin(m.course);
  } else {
    const double r = m.speed / m.yaw_rate, phi1 = m.course + m.yaw_rate * t;
    cx += r * (std::sin(phi1) - std::sin(m.course));
    cy += r * (std::cos(m.course) - std::cos(phi1));
  }
  const double heading = m.heading + m.yaw_rate * t;
  const double grow = m.is_static ? 0.0 : t;
  const double s_lon =
      options_.sigma0 + (options_.growth_lon + options_.growth_speed * m.speed) * grow;
  const double s_lat = options_.sigma0 + options_.growth_lat * grow;
  const double ext_lon = m.half_length + kExtentSigmas * s_lon;
  const double ext_lat = m.half_width + kExtentSigmas * s_lat;
  const double ch = std::cos(heading), sh = std::sin(heading);
  const double ex = std::abs(ch) * ext_lon + std::abs(sh) * ext_lat;
  const double ey = std::abs(sh) * ext_lon + std::abs(ch) * ext_lat;
  const double res = g.resolution;
  const int i0 = std::max(0, static_cast<int>(std::ceil((cx - ex - g.origin_x) / res - 0.5)));
  const int i1 =
      std::min(g.size_x - 1, static_cast<int>(std::floor((cx + ex - g.origin_x) / res - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((cy - ey - g.origin_y) / res - 0.5)));
  const int j1 =
      std::min(g.size_y - 1, static_cast<int>(std::floor((cy + ey - g.origin_y) / res - 0.5)));
  if (i0 > i1 || j0 > j1) return;

  // Table lookup of Phi(z) with linear interpolation, z in sigma units.
  const float* table = phi_table_.data();
  const float scale = static_cast<float>(kPhiSamples / (2.0 * kPhiRange));
  auto phi = [table, scale](float z) {
    float f = (z + static_cast<float>(kPhiRange)) * scale;
    if (f <= 0.0f) return 0.0f;
    if (f >= static_cast<float>(kPhiSamples)) return 1.0f;
    const int k = static_cast<int>(f);
    const float a = f - k;
    return table[k] + a * (table[k + 1] - table[k]);
  };
  const float inv_lon = static_cast<float>(1.0 / s_lon), inv_lat = static_cast<float>(1.0 / s_lat);
  const float hl = static_cast<float>(m.half_length) * inv_lon;
  const float hw = static_cast<float>(m.half_width) * inv_lat;
  // Box-frame offsets are affine in the cell index: p = p_row + i * dp_i, q = q_row + i * dq_i.
  const float dp_i = static_cast<float>(res * ch) * inv_lon;
  const float dq_i = static_cast<float>(-res * sh) * inv_lat;
  for (int j = j0; j <= j1; ++j) {
    const double dy = g.CellCenterY(j) - cy;
    const double dx0 = g.CellCenterX(i0) - cx;
    float p = static_cast<float>((dx0 * ch + dy * sh)) * inv_lon;
    float q = static_cast<float>((-dx0 * sh + dy * ch)) * inv_lat;
    float* row = free_slice + static_cast<size_t>(j) * g.size_x;
    for (int i = i0; i <= i1; ++i, p += dp_i, q += dq_i) {
      const float along = phi(hl - p) + phi(hl + p) - 1.0f;
      if (along <= 0.0f) continue;
      const float across = phi(hw - q) + phi(hw + q) - 1.0f;
      if (across <= 0.0f) continue;
      row[i] *= 1.0f - along * across;
    }
  }
}

void ConstantVelocityPredictor::Predict(const PlannerInput& input, std::vector<float>* occupancy) {
  const OccupancyGridOptions& g = options_.grid;
  occupancy->resize(g.grid.cells() * g.num_slices);
  PredictInto(input, occupancy->data());
}

void ConstantVelocityPredictor::PredictInto(const PlannerInput& input, float* out) {
  const OccupancyGridOptions& g = options_.grid;
  const size_t cells = g.grid.cells();
  float* const end = out + cells * g.num_slices;
  // Accumulate the probability that a cell stays free, then O = 1 - free.
  std::fill(out, end, 1.0f);
  for (const ObservedAgent& agent : input.agents) {
    if (agent.history.empty() || !agent.current().valid) continue;
    if (!options_.include_static && agent.type == AgentType::kStaticObject) continue;
    const Motion m = MotionOf(agent, input.ego.pose);
    for (int tau = 1; tau <= g.num_slices; ++tau) {
      Accumulate(m, tau * g.slice_dt, out + (tau - 1) * cells);
    }
  }
  for (float* v = out; v != end; ++v) *v = std::clamp(1.0f - *v, 0.0f, 1.0f);
}

}  // namespace g2dp
