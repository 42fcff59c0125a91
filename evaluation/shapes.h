// Shapes as unions of rectangles, for the IDM agents' occupancy queries: a box, a polyline
// buffered by a half width with flat caps (one rectangle per run of nearly collinear segments;
// the small wedges of round joins at bends are not covered), or a union of those.
#pragma once

#include <vector>

#include "evaluation/map_index.h"

namespace g2dp {

struct Shape {
  std::vector<OrientedBox> parts;
  Aabb bound;

  void Add(const OrientedBox& box);
  void Clear() { parts.clear(); }
  bool empty() const { return parts.empty(); }
};

// Appends the polyline [points] buffered by `half_width` with flat caps. Consecutive segments are
// merged while their heading stays within `max_bend` (rad) of the run's first segment.
void AddBufferedPolyline(const std::vector<Vec2>& points, double half_width, Shape* shape,
                         double max_bend = 0.035);

bool ShapesIntersect(const Shape& a, const Shape& b);
// Euclidean distance between the two unions (0 when they overlap or touch).
double ShapeDistance(const Shape& a, const Shape& b);
// Exact distance between two rectangles (0 when they overlap or touch).
double BoxDistance(const OrientedBox& a, const OrientedBox& b);

}  // namespace g2dp
