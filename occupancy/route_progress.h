// Route-aligned progress map R(u, v) in [0, 1] (paper section III.B, "Route-Aligned Progress"):
// low near the route centreline and lower the further ahead along the route a cell lies.
//
// The route's lane centrelines (joined in route order, see RouteCenterline) are drawn one cell
// wide into the ego-centric grid; cv::distanceTransform (L2, 5x5 mask, with per-pixel labels)
// gives every cell centre c its distance d(c) in metres to the nearest drawn route cell n(c), and
// the labels identify n(c), whose arc length s(n) along the route is known exactly (the centre of
// n projected on the route segment drawn there). With s_ego the arc length of the ego's
// projection onto the route and the options below,
//
//   L(c) = min(1, d(c) / lateral_scale)                                   lateral cost
//   A(c) = min_attraction + (1 - min_attraction) clamp((s(n(c)) - s_ego) / progress_range, 0, 1)
//   R(c) = 1 - (1 - L(c)) A(c)
//
// so R = 1 - min_attraction on the route at (or behind) the ego, R -> 0 on the route
// progress_range metres ahead, and R = 1 at lateral_scale metres or more from the route. Without
// a route (or with none of it inside the grid) R = 1 everywhere. Accuracy: d is within ~2 % of
// the Euclidean distance to the drawn cells, which lie within half a cell of the true centreline.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/planner.h"
#include "occupancy/cost_volume.h"

namespace g2dp {

struct RouteProgressOptions {
  double lateral_scale = 4.0;    // m
  double progress_range = 60.0;  // m
  double min_attraction = 0.5;   // A on the route at the ego, in [0, 1]

  template <typename V>
  void Visit(V& v) {
    v("lateral_scale", lateral_scale, "distance (m) from the route at which R saturates at 1");
    v("progress_range", progress_range, "route progress (m) over which R falls to its minimum");
    v("min_attraction", min_attraction, "attraction A of the route at the ego, in [0, 1]");
  }
  bool IsValid(std::string* error) const;
};

// Computes R on a fixed grid; scratch images are kept between calls (not thread-safe: one per
// worker).
class RouteProgressMap {
 public:
  RouteProgressMap(GridSpec grid, RouteProgressOptions options);  // throws on invalid options

  const GridSpec& grid() const { return grid_; }
  // R for the step into *out (resized to grid.cells(), reused). Needs input.map and input.route.
  void Compute(const PlannerInput& input, std::vector<float>* out);

 private:
  GridSpec grid_;
  RouteProgressOptions options_;
  cv::Mat segment_ids_;  // CV_32S, 1 + index of the route segment drawn at a cell, 0 elsewhere
  cv::Mat free_;         // CV_8U, 0 on drawn route cells, 255 elsewhere
  cv::Mat distance_;     // CV_32F, pixels
  cv::Mat labels_;       // CV_32S
  std::vector<float> label_progress_;
};

}  // namespace g2dp
