// The linear energy that stands in for surrogate-gradient terms (see surrogate_energy.h).
#include "guidance/surrogate_energy.h"

#include <cmath>
#include <utility>

namespace g2dp {

LinearEnergy::LinearEnergy(std::string name, TrajectoryGradient slope, double offset)
    : name_(std::move(name)), slope_(std::move(slope)), offset_(offset) {}

bool LinearEnergy::Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const {
  if (x.size() != slope_.rows()) return false;
  double total = offset_;
  for (int k = 0; k < x.size(); ++k) {
    total += slope_(k, 0) * x.poses[k].x + slope_(k, 1) * x.poses[k].y +
             slope_(k, 2) * x.poses[k].heading;
  }
  if (grad) *grad = slope_;
  *value = total;
  return std::isfinite(total);
}

}  // namespace g2dp
