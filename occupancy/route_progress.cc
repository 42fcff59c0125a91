#include "occupancy/route_progress.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "occupancy/grid_painter.h"
#include "occupancy/map_lookup.h"

namespace g2dp {

bool RouteProgressOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(lateral_scale > 0.0)) {
    why << "lateral_scale must be > 0, got " << lateral_scale;
  } else if (!(progress_range > 0.0)) {
    why << "progress_range must be > 0, got " << progress_range;
  } else if (!(min_attraction >= 0.0 && min_attraction <= 1.0)) {
    why << "min_attraction must be in [0, 1], got " << min_attraction;
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

RouteProgressMap::RouteProgressMap(GridSpec grid, RouteProgressOptions options)
    : grid_(grid), options_(options) {
  std::string error;
  if (!grid_.IsValid(&error)) throw std::invalid_argument("RouteProgressMap grid: " + error);
  if (!options_.IsValid(&error)) throw std::invalid_argument("RouteProgressOptions: " + error);
  segment_ids_.create(grid_.size_y, grid_.size_x, CV_32S);
  free_.create(grid_.size_y, grid_.size_x, CV_8U);
}

void RouteProgressMap::Compute(const PlannerInput& input, std::vector<float>* out) {
  out->assign(grid_.cells(), 1.0f);
  if (input.map == nullptr || input.route == nullptr) return;
  const Polyline route = RouteCenterline(*input.map, *input.route);
  if (route.empty()) return;
  const std::vector<Vec2>& pts = route.points();
  const std::vector<double>& arc = route.arc_lengths();

  // Draw each segment with its own id (shift 0: exact cell centres are what is labelled below).
  segment_ids_.setTo(0);
  const Pose2& ego = input.ego.pose;
  const double c = std::cos(ego.heading), s = std::sin(ego.heading);
  auto to_pixel = [&](const Vec2& p) {
    const double dx = p.x() - ego.x, dy = p.y() - ego.y;
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    return cv::Point2d((lx - grid_.origin_x) / grid_.resolution - 0.5,
                       (ly - grid_.origin_y) / grid_.resolution - 0.5);
  };
  std::vector<cv::Point2d> pix(pts.size());
  for (size_t k = 0; k < pts.size(); ++k) pix[k] = to_pixel(pts[k]);
  const cv::Rect bounds(0, 0, grid_.size_x, grid_.size_y);
  bool any = false;
  for (size_t k = 0; k + 1 < pts.size(); ++k) {
    cv::Point a(static_cast<int>(std::lround(pix[k].x)), static_cast<int>(std::lround(pix[k].y)));
    cv::Point b(static_cast<int>(std::lround(pix[k + 1].x)),
                static_cast<int>(std::lround(pix[k + 1].y)));
    if (!cv::clipLine(bounds, a, b)) continue;
    cv::line(segment_ids_, a, b, cv::Scalar(static_cast<double>(k + 1)), 1, cv::LINE_8);
    any = true;
  }
  if (!any) return;

  cv::compare(segment_ids_, 0, free_, cv::CMP_EQ);  // 255 where no route, 0 on the route
  cv::distanceTransform(free_, distance_, labels_, cv::DIST_L2, cv::DIST_MASK_5,
                        cv::DIST_LABEL_PIXEL);

  // Arc length (relative to the ego) of every labelled route cell.
  const double s_ego = route.Project(ego.position()).arc_length;
  label_progress_.assign(static_cast<size_t>(grid_.cells()) + 1, 0.0f);
  for (int j = 0; j < grid_.size_y; ++j) {
    const int* ids = segment_ids_.ptr<int>(j);
    const int* lab = labels_.ptr<int>(j);
    for (int i = 0; i < grid_.size_x; ++i) {
      if (ids[i] == 0) continue;
      const int k = ids[i] - 1;
      const Vec2 d = pts[k + 1] - pts[k];
      const Vec2 p(i - pix[k].x, j - pix[k].y);
      const Vec2 dp(pix[k + 1].x - pix[k].x, pix[k + 1].y - pix[k].y);
      const double f = std::clamp(p.dot(dp) / std::max(dp.squaredNorm(), 1e-12), 0.0, 1.0);
      const size_t label = static_cast<size_t>(lab[i]);
      if (label < label_progress_.size()) {
        label_progress_[label] = static_cast<float>(arc[k] + f * d.norm() - s_ego);
      }
    }
  }

  const float res = static_cast<float>(grid_.resolution);
  const float inv_lat = static_cast<float>(1.0 / options_.lateral_scale);
  const float inv_range = static_cast<float>(1.0 / options_.progress_range);
  const float a_min = static_cast<float>(options_.min_attraction);
  float* r = out->data();
  for (int j = 0; j < grid_.size_y; ++j) {
    const float* dist = distance_.ptr<float>(j);
    const int* lab = labels_.ptr<int>(j);
    for (int i = 0; i < grid_.size_x; ++i) {
      const float lateral = std::min(1.0f, dist[i] * res * inv_lat);
      const size_t label = static_cast<size_t>(lab[i]);
      const float progress = label < label_progress_.size() ? label_progress_[label] : 0.0f;
      const float attraction =
          a_min + (1.0f - a_min) * std::clamp(progress * inv_range, 0.0f, 1.0f);
      r[j * grid_.size_x + i] = 1.0f - (1.0f - lateral) * attraction;
    }
  }
}

}  // namespace g2dp
