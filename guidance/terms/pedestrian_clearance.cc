// pedestrian_clearance: keep a margin from vulnerable road users (pedestrians and cyclists). The
// worked example of docs/extending.md: a whole energy term in one file, registered by the
// G2DP_ENERGY_TERM_FILE function at its end, usable in guidance and in the NLP refiners from YAML.
//
// The ego footprint is covered by n discs of radius r_e (refine/clearance.h's cover: n =
// clamp(ceil(L / W), 1, discs), r_e = sqrt((L / 2n)^2 + (W / 2)^2)) centred at distances o_i from
// the rear axle along the heading; a road user j at time tau = k dt is a disc of radius
// r_j = max(length, width) / 2 at its box centre q_jk (its constant-velocity or logged future).
// With the ego disc centre c_ik = p_k + o_i (cos theta_k, sin theta_k) and the gap
// d_ijk = |c_ik - q_jk| - r_e - r_j,
//
//   E(x) = sum_{k=1..N} sum_j sum_i max(0, m - d_ijk)^2          (m = margin)
//
// zero at a clearance of m or more, growing quadratically inside it (C1, so gradient-based
// guidance and Ipopt see a smooth field). Gradient, with h = max(0, m - d) and u the unit vector
// from q_jk to c_ik:
//
//   dE/d(x_k, y_k) = -2 h u,    dE/d theta_k = -2 h u . o_i (-sin theta_k, cos theta_k).
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/energy.h"
#include "guidance/energy_context.h"
#include "guidance/energy_registry.h"

namespace g2dp {
namespace {

class PedestrianClearanceEnergy : public EnergyTerm {
 public:
  struct Options {
    double margin = 1.5;                   // m of clearance below which the cost grows
    std::string neighbours = "predicted";  // predicted (constant velocity) | oracle (the log)
    int discs = 3;                         // ego discs, at most

    template <typename V>
    void Visit(V& v) {
      v("margin", margin, "m of clearance to pedestrians and cyclists below which E grows");
      v("neighbours", neighbours, "futures of the road users: predicted | oracle");
      v("discs", discs, "discs covering the ego footprint, at most");
    }
    bool IsValid(std::string* error) const {
      if (!(margin > 0.0) || !std::isfinite(margin)) {
        *error = "margin must be finite and > 0";
        return false;
      }
      if (neighbours != "predicted" && neighbours != "oracle") {
        *error = "neighbours must be predicted or oracle, not '" + neighbours + "'";
        return false;
      }
      if (discs < 1) {
        *error = "discs must be >= 1";
        return false;
      }
      return true;
    }
  };

  static ContextNeeds Needs(const Options& options) {
    ContextNeeds needs;
    (options.neighbours == "oracle" ? needs.oracle_futures : needs.predicted_futures) = true;
    return needs;
  }

  PedestrianClearanceEnergy(const EnergyContext& context, const Options& options)
      : margin_(options.margin), futures_dt_(context.dt) {
    const auto& futures =
        options.neighbours == "oracle" ? context.oracle_futures : context.predicted_futures;
    if (!futures) {
      throw std::invalid_argument("pedestrian_clearance: the context has no " + options.neighbours +
                                  " futures");
    }
    futures_ = futures;  // keeps users_ valid
    for (const NeighbourFuture& future : *futures_) {
      if (IsVulnerable(future.type)) users_.push_back(&future);
    }
    const double length = context.vehicle.length(), width = context.vehicle.width;
    const int n =
        std::clamp(static_cast<int>(std::ceil(length / std::max(width, 1e-3))), 1, options.discs);
    ego_radius_ = std::hypot(length / (2.0 * n), width / 2.0);
    const double rear = context.vehicle.rear_axle_to_center() - length / 2.0;
    for (int i = 0; i < n; ++i) offsets_.push_back(rear + (2 * i + 1) * length / (2.0 * n));
  }

  std::string_view name() const override { return "pedestrian_clearance"; }

  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override {
    if (grad) grad->setZero(x.size(), 3);
    double total = 0.0;
    for (int k = 1; k < x.size(); ++k) {
      const int tau = static_cast<int>(std::lround(k * x.dt / futures_dt_));
      for (const NeighbourFuture* user : users_) {
        if (tau >= static_cast<int>(user->boxes.size()) || !user->valid[tau]) continue;
        total += AddPair(x.poses[k], user->boxes[tau], k, grad);
      }
    }
    *value = total;
    return std::isfinite(total) && (!grad || grad->allFinite());
  }

 private:
  // sum_i h_i^2 for one road user at pose k, its gradient added into row k of `grad`.
  double AddPair(const Pose2& pose, const OrientedBox& box, int k, TrajectoryGradient* grad) const {
    const double c = std::cos(pose.heading), s = std::sin(pose.heading);
    const double reach = ego_radius_ + std::max(box.length, box.width) / 2.0 + margin_;
    double sum = 0.0;
    for (double o : offsets_) {
      const Vec2 d(pose.x + o * c - box.center.x(), pose.y + o * s - box.center.y());
      const double distance = d.norm();
      const double h = reach - distance;  // m - gap
      if (h <= 0.0 || distance < 1e-9) continue;
      sum += h * h;
      if (grad == nullptr) continue;
      const Vec2 u = d / distance;
      (*grad)(k, 0) += -2.0 * h * u.x();
      (*grad)(k, 1) += -2.0 * h * u.y();
      (*grad)(k, 2) += -2.0 * h * (u.x() * (-o * s) + u.y() * (o * c));
    }
    return sum;
  }

  double margin_;
  double futures_dt_;
  std::shared_ptr<const std::vector<NeighbourFuture>> futures_;
  std::vector<const NeighbourFuture*> users_;  // the vulnerable ones among futures_
  double ego_radius_ = 0.0;
  std::vector<double> offsets_;  // disc centres from the rear axle along the heading
};

}  // namespace

G2DP_ENERGY_TERM_FILE(pedestrian_clearance) {
  RegisterEnergyTerm<PedestrianClearanceEnergy>(
      registry, "pedestrian_clearance",
      "squared hinge on the clearance to pedestrians and cyclists below a margin");
}

}  // namespace g2dp
