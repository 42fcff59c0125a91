#include "occupancy/bev_rasterizer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "occupancy/grid_painter.h"
#include "occupancy/map_lookup.h"

namespace g2dp {

const char* StaticChannelName(int channel) {
  static const char* kNames[kNumStaticChannels] = {"drivable_area",
                                                   "lane_centerline",
                                                   "lane_direction_cos",
                                                   "lane_direction_sin",
                                                   "lane_boundary",
                                                   "crosswalk",
                                                   "route",
                                                   "red_stop_line"};
  return channel >= 0 && channel < kNumStaticChannels ? kNames[channel] : "unknown";
}

bool BevRasterOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  std::string grid_error;
  if (!grid.IsValid(&grid_error)) {
    why << "grid: " << grid_error;
  } else if (history_frames < 1) {
    why << "history_frames must be >= 1, got " << history_frames;
  } else if (history_stride < 1) {
    why << "history_stride must be >= 1, got " << history_stride;
  } else if (shift_bits < 0 || shift_bits > 8) {
    why << "shift_bits must be in [0, 8], got " << shift_bits;
  } else if (!(line_width >= 0.0)) {
    why << "line_width must be >= 0, got " << line_width;
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

BevRasterizer::BevRasterizer(BevRasterOptions options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("BevRasterOptions: " + error);
}

void BevRasterizer::Rasterize(const PlannerInput& input, BevRasters* out) const {
  RasterizeDynamic(input, out);
  RasterizeStatic(input, out);
}

void BevRasterizer::RasterizeInto(const PlannerInput& input, float* planes) const {
  DynamicInto(input, planes);
  StaticInto(input, planes + static_cast<size_t>(options_.DynamicPlanes()) * options_.grid.cells());
}

void BevRasterizer::RasterizeDynamic(const PlannerInput& input, BevRasters* out) const {
  out->grid = options_.grid;
  out->history_frames = options_.history_frames;
  out->dynamic_history.resize(static_cast<size_t>(options_.DynamicPlanes()) * out->grid.cells());
  DynamicInto(input, out->dynamic_history.data());
}

void BevRasterizer::RasterizeStatic(const PlannerInput& input, BevRasters* out) const {
  out->grid = options_.grid;
  out->history_frames = options_.history_frames;
  out->static_map.resize(static_cast<size_t>(kNumStaticChannels) * out->grid.cells());
  StaticInto(input, out->static_map.data());
}

void BevRasterizer::DynamicInto(const PlannerInput& input, float* dynamic) const {
  const int t_hist = options_.history_frames;
  const size_t cells = options_.grid.cells();
  std::fill(dynamic, dynamic + options_.DynamicPlanes() * cells, 0.0f);
  GridPainter painter(options_.grid, input.ego.pose, options_.shift_bits);
  for (const ObservedAgent& agent : input.agents) {
    const int channel = static_cast<int>(agent.type);
    if (agent.history.empty() || channel < 0 || channel >= kNumDynamicChannels) continue;
    const double radius = 0.5 * std::hypot(agent.length, agent.width);
    for (int k = 0; k < t_hist; ++k) {
      const int index =
          static_cast<int>(agent.history.size()) - 1 - (t_hist - 1 - k) * options_.history_stride;
      if (index < 0) continue;
      const AgentState& s = agent.history[index];
      if (!s.valid || !painter.MayTouch(s.position(), radius)) continue;
      OrientedBox box{s.position(), s.heading, agent.length, agent.width};
      cv::Mat plane = painter.Wrap(dynamic + (channel * t_hist + k) * cells);
      painter.FillBox(plane, box, 1.0);
    }
  }
}

namespace {

// The lane-direction planes: each centreline segment of the lanes within reach, in map order, is a
// band of the lane's width holding cos and sin of its heading relative to the ego (a later segment
// over an earlier one). Drawn once per segment, as its index into an id plane whose cells then
// take that segment's values: the same cells and values as drawing every segment into both
// planes, with half the line drawing.
void DrawLaneDirections(GridPainter& painter, const Map& map, double ego_heading, float* cos_plane,
                        float* sin_plane) {
  const GridSpec& g = painter.grid();
  thread_local std::vector<int32_t> ids;
  thread_local std::vector<float> cos_of, sin_of;  // per segment id - 1
  ids.assign(g.cells(), 0);
  cos_of.clear();
  sin_of.clear();
  cv::Mat id_plane(g.size_y, g.size_x, CV_32S, ids.data());
  for (const Lane& lane : map.lanes) {
    if (!painter.MayTouch(lane.centerline.points(), lane.width)) continue;
    const std::vector<Vec2>& pts = lane.centerline.points();
    for (size_t k = 0; k + 1 < pts.size(); ++k) {
      const Vec2 d = pts[k + 1] - pts[k];
      const double rel = std::atan2(d.y(), d.x()) - ego_heading;
      cos_of.push_back(static_cast<float>(std::cos(rel)));
      sin_of.push_back(static_cast<float>(std::sin(rel)));
      painter.DrawSegment(id_plane, pts[k], pts[k + 1], static_cast<double>(cos_of.size()),
                          lane.width);
    }
  }
  for (int c = 0; c < g.cells(); ++c) {
    if (ids[c] == 0) continue;
    cos_plane[c] = cos_of[ids[c] - 1];
    sin_plane[c] = sin_of[ids[c] - 1];
  }
}

}  // namespace

void BevRasterizer::StaticInto(const PlannerInput& input, float* static_planes) const {
  const size_t cells = options_.grid.cells();
  std::fill(static_planes, static_planes + kNumStaticChannels * cells, 0.0f);
  if (input.map == nullptr) return;
  const Map& map = *input.map;
  GridPainter painter(options_.grid, input.ego.pose, options_.shift_bits);
  auto plane = [&](int c) { return painter.Wrap(static_planes + c * cells); };
  cv::Mat drivable = plane(kDrivableArea), centerline = plane(kLaneCenterline);
  cv::Mat boundary = plane(kLaneBoundary), crosswalk = plane(kCrosswalk);
  cv::Mat route = plane(kRoute), stop = plane(kRedStopLine);
  const double line = options_.line_width;

  for (const Polygon& area : map.drivable_area) {
    if (painter.MayTouch(area, 0.0)) painter.FillPolygon(drivable, area, 1.0);
  }
  for (const Lane& lane : map.lanes) {
    if (painter.MayTouch(lane.centerline.points(), lane.width)) {
      painter.FillPolygon(drivable, lane.AsPolygon(), 1.0);
    }
  }
  DrawLaneDirections(painter, map, input.ego.pose.heading,
                     static_planes + kLaneDirectionCos * cells,
                     static_planes + kLaneDirectionSin * cells);
  // Lines go on top of the direction bands so that every lane's own line is visible.
  for (const Lane& lane : map.lanes) {
    if (!painter.MayTouch(lane.centerline.points(), lane.width)) continue;
    painter.DrawPolyline(centerline, lane.centerline.points(), 1.0, line);
    painter.DrawPolyline(boundary, lane.left_boundary, 1.0, line);
    painter.DrawPolyline(boundary, lane.right_boundary, 1.0, line);
  }
  for (const Crosswalk& cw : map.crosswalks) {
    if (painter.MayTouch(cw.polygon, 0.0)) painter.FillPolygon(crosswalk, cw.polygon, 1.0);
  }
  if (input.route != nullptr) {
    for (int id : input.route->lane_ids) {
      const Lane* lane = FindLaneById(map, id);
      if (lane && painter.MayTouch(lane->centerline.points(), lane->width)) {
        painter.FillPolygon(route, lane->AsPolygon(), 1.0);
      }
    }
  }
  for (const TrafficLight& light : map.traffic_lights) {
    if (input.frame < 0 || input.frame >= static_cast<int>(light.states.size()) ||
        light.states[input.frame] != TrafficLightState::kRed) {
      continue;
    }
    double width = 0.0;
    for (int id : light.lane_ids) {
      if (const Lane* lane = FindLaneById(map, id)) width = std::max(width, lane->width);
    }
    if (width == 0.0) width = 3.5;
    const Vec2 across(-std::sin(light.stop_line_heading), std::cos(light.stop_line_heading));
    const Vec2 a = light.stop_line_center - 0.5 * width * across;
    const Vec2 b = light.stop_line_center + 0.5 * width * across;
    painter.DrawSegment(stop, a, b, 1.0, line);
  }
}

}  // namespace g2dp
