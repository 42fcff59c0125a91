// The guidance figure (`g2dp render guidance`): one planning call of a guided planner drawn over
// the scenario, with
//   - the cost volume psi as a heatmap: max over tau of psi_tau(u, v) (`tau: 0`, the default), or
//     the slice psi_tau;
//   - the sample without guidance (dashed blue) and with it (red), the same noise seed, and the
//     ego box at t = tau * slice_dt on each (tau = 20 when the heatmap is the max);
//   - arrows -dE/d(x, y) of the strategy's energy at the unguided sample's poses (the direction
//     the guidance pushes; length = arrow_scale * |grad| metres, capped at 3 m);
//   - a title with the planner, the frame and E of both samples.
// Works with any checkpoint (a randomly initialised one draws a random trajectory).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/scenario.h"
#include "experiments/assembly/guided_planner_factory.h"

namespace g2dp {

struct RenderGuidanceOptions {
  int tau = 0;                     // heatmap slice; 0 = max over tau
  double view_m = 70.0;            // side of the square view, centred 15 m ahead of the ego
  double meters_per_pixel = 0.08;  // image resolution
  double alpha = 0.65;             // heatmap blend weight
  double arrow_scale = 20.0;       // m of arrow per unit of |dE/d(x, y)| (per metre)

  template <typename V>
  void Visit(V& v) {
    v("tau", tau, "cost slice psi_tau drawn; 0 = max over tau");
    v("view_m", view_m, "side of the square view (m)");
    v("meters_per_pixel", meters_per_pixel, "image resolution (m per pixel)");
    v("alpha", alpha, "heatmap blend weight in [0, 1]");
    v("arrow_scale", arrow_scale, "arrow length (m) per unit energy gradient (1/m)");
  }
  bool IsValid(std::string* error) const;
};

// The figure of `snapshot` (a GuidedPlanner::Snapshot at `frame` of `scenario`); `title` names the
// planner. Throws std::invalid_argument on invalid options.
cv::Mat RenderGuidance(const Scenario& scenario, int frame, const GuidanceSnapshot& snapshot,
                       const std::string& title, const RenderGuidanceOptions& options);

// The max over tau of every cell of `volume` (one slice's layout).
std::vector<float> MaxOverTau(const CostVolume& volume);

}  // namespace g2dp
