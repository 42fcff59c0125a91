// Metrics over the ego route on the map: drivable_area_compliance (2.2),
// driving_direction_compliance (2.3), ego_progress_along_expert_route / ego_is_making_progress
// (2.4, 2.5) and speed_limit_compliance (2.7).
#include <algorithm>
#include <cmath>
#include <limits>

#include "evaluation/metrics.h"

namespace g2dp {
namespace {

std::vector<long long> TimestampsUs(const std::vector<EgoState>& ego) {
  std::vector<long long> t(ego.size());
  for (size_t i = 0; i < ego.size(); ++i) t[i] = std::llround(ego[i].time * 1e6);
  return t;
}

double Sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

}  // namespace

double DrivableAreaCompliance(const MapIndex& map, const EgoGeometry& geo,
                              const MetricOptions& options, std::vector<double>* max_violation) {
  double score = 1.0;
  if (max_violation) max_violation->assign(geo.corners.size(), 0.0);
  for (size_t i = 0; i < geo.corners.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      const Vec2& corner = geo.corners[i][c];
      if (!geo.corner_routes[i][c].empty() || map.InDrivableArea(corner)) continue;
      if (!geo.center_route[i].empty()) {
        double nearest = std::numeric_limits<double>::infinity();
        for (int lane : geo.center_route[i]) {
          nearest = std::min(nearest, map.DistanceToLane(lane, corner));
        }
        if (nearest < options.max_drivable_violation) continue;
      }
      const double distance = map.DistanceToDrivableArea(corner);
      if (max_violation) (*max_violation)[i] = std::max((*max_violation)[i], distance);
      if (!map.has_drivable_area() || distance >= options.max_drivable_violation) score = 0.0;
    }
  }
  return score;
}

DrivingDirectionResult DrivingDirectionCompliance(const MapIndex& map, const EgoGeometry& geo,
                                                  const std::vector<EgoState>& ego,
                                                  const MetricOptions& options) {
  DrivingDirectionResult result;
  const size_t n = geo.centers.size();
  if (n == 0) return result;
  std::vector<double> progress(n, 0.0);
  int remembered = -1;
  bool has_prev = false;
  double d_prev = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (geo.center_route[i].empty()) continue;  // p = 0, remembered lane kept
    const int lane = geo.center_route[i][0];
    if (lane != remembered) {
      remembered = lane;
      has_prev = false;
      continue;
    }
    const double d = map.lane(lane).lane->centerline.Project(geo.centers[i]).arc_length;
    if (i > 0 && has_prev && d != 0.0) progress[i] = d - d_prev;
    d_prev = d;
    has_prev = true;
  }
  int window = 0;
  if (n > 1) {
    const std::vector<long long> t = TimestampsUs(ego);
    const double mean_dt_us = static_cast<double>(t.back() - t.front()) / (n - 1);
    window = static_cast<int>(1e6 * options.direction_horizon / mean_dt_us);
  }
  double running = 0.0;
  double min_sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    running += progress[i];
    if (static_cast<int>(i) - window - 1 >= 0) running -= progress[i - window - 1];
    min_sum = std::min(min_sum, running);
  }
  result.max_backward = std::abs(min_sum);
  if (result.max_backward < options.direction_compliance) {
    result.score = 1.0;
  } else if (result.max_backward < options.direction_violation) {
    result.score = 0.5;
  } else {
    result.score = 0.0;
  }
  return result;
}

ExpertRoute BuildExpertRoute(const MapIndex& map, const std::vector<Vec2>& expert_centers) {
  ExpertRoute expert;
  expert.roadblocks = BuildRouteRoadblocks(map, ExtractCenterRoute(map, expert_centers));
  expert.expert_progress = Sum(ProgressAlongRoadblocks(map, expert.roadblocks, expert_centers));
  return expert;
}

ProgressResult ProgressAlongExpertRoute(const MapIndex& map, const EgoGeometry& geo,
                                        const ExpertRoute& expert, const MetricOptions& options) {
  ProgressResult result;
  if (!expert.roadblocks.empty()) {
    result.ego_progress = Sum(ProgressAlongRoadblocks(map, expert.roadblocks, geo.centers));
    const double thr = options.progress_threshold;
    if (result.ego_progress < -thr) {
      result.ratio = 0.0;
    } else {
      result.ratio =
          std::min(1.0, std::max(result.ego_progress, thr) / std::max(expert.expert_progress, thr));
    }
  }
  result.making_progress = result.ratio >= options.making_progress_ratio ? 1.0 : 0.0;
  return result;
}

SpeedLimitResult SpeedLimitCompliance(const MapIndex& map, const EgoGeometry& geo,
                                      const std::vector<EgoState>& ego,
                                      const MetricOptions& options) {
  SpeedLimitResult result;
  const size_t n = ego.size();
  double overspeed_sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const std::vector<int>& objects = geo.center_route[i];
    if (objects.empty()) continue;
    double limit = 0.0;
    bool known = true;
    if (!map.lane(objects[0]).is_connector) {
      limit = map.lane(objects[0]).lane->speed_limit;
      known = limit > 0.0;
    } else {
      bool any = false;
      for (int c : objects) {
        for (const std::vector<int>* edges : {&map.lane(c).incoming, &map.lane(c).outgoing}) {
          for (int e : *edges) {
            const double l = map.lane(e).lane->speed_limit;
            if (!(l > 0.0)) known = false;
            limit = std::max(limit, l);
            any = true;
          }
        }
      }
      known = known && any;
    }
    if (!known) continue;
    const double over = ego[i].speed() - limit;
    if (over > 0.0) {
      overspeed_sum += over;
      result.max_overspeed = std::max(result.max_overspeed, over);
    }
  }
  if (overspeed_sum <= 0.0 || n < 2) return result;
  const std::vector<long long> t = TimestampsUs(ego);
  const double duration = static_cast<double>(t.back() - t.front()) / 1e6;
  if (duration <= 0.0) return result;
  const double dt = duration / (n - 1);
  result.score = std::max(0.0, 1.0 - overspeed_sum * dt / (options.max_overspeed * duration));
  return result;
}

}  // namespace g2dp
