// ego_is_comfortable (nuplan_metrics.md 2.8): six Savitzky-Golay-filtered series, rounded to 8
// decimals, each strictly inside its bounds at every sample.
#include <cmath>

#include "core/savitzky_golay.h"
#include "evaluation/metrics.h"

namespace g2dp {
namespace {

constexpr int kAccelWindow = 8;
constexpr int kJerkWindow = 15;
constexpr int kYawWindow = 5;

struct Bound {
  const char* name;
  double lo, hi;
};
constexpr Bound kLonAccel{"lon_acceleration", -4.05, 2.40};
constexpr Bound kLatAccel{"lat_acceleration", -4.89, 4.89};
constexpr Bound kLonJerk{"lon_jerk", -4.13, 4.13};
constexpr Bound kJerk{"jerk", -8.37, 8.37};
constexpr Bound kYawRate{"yaw_rate", -0.95, 0.95};
constexpr Bound kYawAccel{"yaw_acceleration", -1.93, 1.93};

// Mean spacing of the timestamps (integer microseconds, as nuPlan stores them), in s.
double MeanDt(const std::vector<EgoState>& ego) {
  if (ego.size() < 2) return 0.1;
  const long long first = std::llround(ego.front().time * 1e6);
  const long long last = std::llround(ego.back().time * 1e6);
  return (static_cast<double>(last - first) / 1e6) / static_cast<double>(ego.size() - 1);
}

std::vector<double> SmoothAccel(const std::vector<double>& raw) {
  std::vector<double> out = SavitzkyGolayFilter(raw, kAccelWindow, 2, 0, 1.0);
  for (double& v : out) v = Round8(v);
  return out;
}

std::vector<double> Derivative(const std::vector<double>& y, int window, int order, int deriv,
                               double dt) {
  std::vector<double> out = SavitzkyGolayFilter(y, window, order, deriv, dt);
  for (double& v : out) v = Round8(v);
  return out;
}

bool Inside(const std::vector<double>& series, const Bound& bound) {
  for (double v : series) {
    if (!(v > bound.lo && v < bound.hi)) return false;
  }
  return true;
}

}  // namespace

EgoComfortSeries ComputeComfortSeries(const std::vector<EgoState>& ego,
                                      const VehicleParameters& vehicle) {
  EgoComfortSeries s;
  if (ego.empty()) return s;
  const double d = vehicle.rear_axle_to_center();
  const size_t n = ego.size();
  std::vector<double> ax(n), ay(n), magnitude(n), heading(n);
  for (size_t i = 0; i < n; ++i) {
    const EgoState& e = ego[i];
    // nuPlan's rigid-body shift as coded: displacement (d, 0) times omega^2 and times alpha.
    ax[i] = e.ax + d * e.yaw_rate * e.yaw_rate + d * e.yaw_acceleration;
    ay[i] = e.ay;
    magnitude[i] = std::hypot(e.ax, e.ay);
    heading[i] = e.pose.heading;
  }
  const double dt = MeanDt(ego);
  s.lon_acceleration = SmoothAccel(ax);
  s.lat_acceleration = SmoothAccel(ay);
  s.lon_jerk = Derivative(s.lon_acceleration, kJerkWindow, 2, 1, dt);
  s.jerk = Derivative(SmoothAccel(magnitude), kJerkWindow, 2, 1, dt);
  const std::vector<double> unwrapped = UnwrapAngles(heading);
  s.yaw_rate = Derivative(unwrapped, kYawWindow, 2, 1, dt);
  s.yaw_acceleration = Derivative(unwrapped, kYawWindow, 3, 2, dt);
  return s;
}

ComfortResult EgoIsComfortable(const std::vector<EgoState>& ego, const VehicleParameters& vehicle) {
  ComfortResult result;
  const EgoComfortSeries s = ComputeComfortSeries(ego, vehicle);
  const std::pair<const std::vector<double>*, Bound> checks[] = {
      {&s.lon_acceleration, kLonAccel}, {&s.lat_acceleration, kLatAccel},
      {&s.lon_jerk, kLonJerk},          {&s.jerk, kJerk},
      {&s.yaw_rate, kYawRate},          {&s.yaw_acceleration, kYawAccel}};
  for (const auto& [series, bound] : checks) {
    if (!Inside(*series, bound)) {
      result.score = 0.0;
      result.first_violation = bound.name;
      return result;
    }
  }
  return result;
}

}  // namespace g2dp
