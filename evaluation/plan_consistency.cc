#include "evaluation/plan_consistency.h"

#include <algorithm>
#include <cmath>

namespace g2dp {
namespace {

double OrderStatistic(std::vector<double>& values, double q) {
  const size_t k = static_cast<size_t>(std::floor(q * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

bool Reaches(const Trajectory& plan, double t) {
  return !plan.empty() && t <= plan.start_time + plan.duration() + 1e-9;
}

}  // namespace

PlanChange MeasurePlanChange(const SimulationLog& log, double lookahead_s) {
  std::vector<double> distances;
  for (size_t k = 1; k < log.steps.size(); ++k) {
    const Trajectory& previous = log.steps[k - 1].plan;
    const Trajectory& current = log.steps[k].plan;
    if (current.empty()) continue;
    const double t = current.start_time + lookahead_s;
    if (!Reaches(previous, t) || !Reaches(current, t) || t < previous.start_time) continue;
    const Pose2 a = previous.PoseAtTime(t), b = current.PoseAtTime(t);
    distances.push_back(std::hypot(a.x - b.x, a.y - b.y));
  }
  PlanChange change;
  change.pairs = static_cast<int>(distances.size());
  if (distances.empty()) return change;
  change.median_m = OrderStatistic(distances, 0.5);
  change.p90_m = OrderStatistic(distances, 0.9);
  return change;
}

PlanAcceleration MeasurePlanAcceleration(const SimulationLog& log) {
  std::vector<double> peaks;
  for (const SimulationStep& step : log.steps) {
    const std::vector<Pose2>& p = step.plan.poses;
    if (p.size() < 4 || !(step.plan.dt > 0.0)) continue;
    double peak = 0.0;
    for (size_t j = 2; j + 1 < p.size(); ++j) {
      peak = std::max(peak, std::hypot(p[j + 1].x - 2.0 * p[j].x + p[j - 1].x,
                                       p[j + 1].y - 2.0 * p[j].y + p[j - 1].y));
    }
    peaks.push_back(peak / (step.plan.dt * step.plan.dt));
  }
  PlanAcceleration out;
  out.calls = static_cast<int>(peaks.size());
  if (peaks.empty()) return out;
  out.median_mps2 = OrderStatistic(peaks, 0.5);
  out.p90_mps2 = OrderStatistic(peaks, 0.9);
  return out;
}

}  // namespace g2dp
