// Energy composition and the gradient checker (see energy.h).
#include "core/energy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

double& Component(Pose2& pose, int c) { return c == 0 ? pose.x : (c == 1 ? pose.y : pose.heading); }

}  // namespace

void WeightedSum::Add(std::unique_ptr<EnergyTerm> term, double weight) {
  terms_.push_back(Entry{std::move(term), weight});
}

bool WeightedSum::Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const {
  last_values_.assign(terms_.size(), 0.0);
  if (grad) grad->setZero(x.size(), 3);
  double total = 0.0;
  bool ok = true;
  for (size_t i = 0; i < terms_.size(); ++i) {
    double term_value = 0.0;
    const bool term_ok = terms_[i].term->Evaluate(x, &term_value, grad ? &scratch_ : nullptr);
    last_values_[i] = term_value;
    if (!term_ok) {
      ok = false;
      continue;
    }
    total += terms_[i].weight * term_value;
    if (grad) *grad += terms_[i].weight * scratch_;
  }
  *value = total;
  return ok && std::isfinite(total);
}

std::string WeightedSum::Breakdown() const {
  std::ostringstream out;
  for (size_t i = 0; i < terms_.size(); ++i) {
    if (i > 0) out << ' ';
    out << terms_[i].term->name() << '=';
    out << (i < last_values_.size() ? last_values_[i] : 0.0) << '*' << terms_[i].weight;
  }
  return out.str();
}

GradientCheckResult CheckEnergyGradient(const EnergyTerm& term, const Trajectory& x, double h,
                                        double abs_tol, double rel_tol,
                                        const std::vector<int>& fixed_poses) {
  constexpr double kSentinel = 1e302;
  GradientCheckResult result;
  TrajectoryGradient analytic(x.size(), 3);
  analytic.setConstant(kSentinel);
  double value = 0.0;
  if (!term.Evaluate(x, &value, &analytic)) {
    result.message = std::string(term.name()) + ": Evaluate failed at the check point";
    return result;
  }
  if (analytic.rows() != x.size()) {
    result.message = std::string(term.name()) + ": gradient has " +
                     std::to_string(analytic.rows()) + " rows for " + std::to_string(x.size()) +
                     " poses";
    return result;
  }
  double worst_ratio = -1.0;
  Trajectory probe = x;
  for (int k = 0; k < x.size(); ++k) {
    if (std::find(fixed_poses.begin(), fixed_poses.end(), k) != fixed_poses.end()) continue;
    for (int c = 0; c < 3; ++c) {
      double plus = 0.0;
      double minus = 0.0;
      const double original = Component(probe.poses[k], c);
      Component(probe.poses[k], c) = original + h;
      const bool ok_plus = term.Evaluate(probe, &plus, nullptr);
      Component(probe.poses[k], c) = original - h;
      const bool ok_minus = term.Evaluate(probe, &minus, nullptr);
      Component(probe.poses[k], c) = original;
      if (!ok_plus || !ok_minus) {
        result.ok = false;
        result.worst_pose = k;
        result.worst_component = c;
        result.message = std::string(term.name()) + ": Evaluate failed at a perturbed point";
        return result;
      }
      const double fd = (plus - minus) / (2.0 * h);
      const double g = analytic(k, c);
      const double err = std::abs(fd - g);
      const double scale = std::max(std::abs(fd), std::abs(g));
      const double tol = abs_tol + rel_tol * scale;
      const double ratio = std::isfinite(err) ? err / tol : std::numeric_limits<double>::infinity();
      result.max_abs_error = std::max(result.max_abs_error, std::isfinite(err) ? err : ratio);
      if (scale > 0.0) result.max_rel_error = std::max(result.max_rel_error, err / scale);
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        result.worst_pose = k;
        result.worst_component = c;
        std::ostringstream msg;
        msg << term.name() << ": pose " << k << " component "
            << "xyh"[c] << " analytic " << g << " vs finite difference " << fd;
        result.message = msg.str();
      }
    }
  }
  result.ok = worst_ratio <= 1.0;
  if (result.ok) result.message.clear();
  return result;
}

}  // namespace g2dp
