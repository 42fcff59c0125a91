// A path along a chain of lanes, resampled uniformly in arc length, with a lateral-offset profile
// d(s) on top: the reference every simulated road user follows.
//
// The pose at (s, d) is  p = c(s) + d n(s),  heading = theta(s) + atan(d'(s) / (1 - kappa(s) d)),
// where c is the concatenated centreline, n its left normal, theta its heading and kappa its
// curvature (smoothed over +-2 m).
#pragma once

#include <vector>

#include "core/geometry.h"
#include "core/map.h"

namespace g2dp {

// The piece of a path that lies on one lane.
struct LaneSpan {
  int lane_id = -1;
  double s_begin = 0.0;
  double s_end = 0.0;
};

class LanePath {
 public:
  static constexpr double kStep = 0.5;  // m between samples

  LanePath() = default;
  // Concatenates the centrelines of `lane_ids` (consecutive lanes should connect end to start).
  LanePath(const Map& map, const std::vector<int>& lane_ids);

  bool empty() const { return points_.size() < 2; }
  double length() const { return length_; }
  const std::vector<LaneSpan>& spans() const { return spans_; }
  std::vector<int> lane_ids() const;

  Vec2 PointAt(double s) const;
  double HeadingAt(double s) const;
  double CurvatureAt(double s) const;
  Vec2 NormalAt(double s) const;
  // c(s) + d n(s).
  Vec2 Position(double s, double d) const;
  // Lane id under arc length s (-1 outside the path).
  int LaneAt(double s) const;
  // Index into spans() of the span holding s (clamped).
  int SpanAt(double s) const;

  // Closest point to p among samples with s in [s_min, s_max], refined on the segment: the arc
  // length and the signed lateral offset (left positive). Returns false when the window is empty.
  bool Project(const Vec2& p, double s_min, double s_max, double* s, double* d) const;

 private:
  double Interp(const std::vector<double>& values, double s) const;
  std::vector<Vec2> points_;
  std::vector<double> heading_;
  std::vector<double> curvature_;
  std::vector<LaneSpan> spans_;
  double length_ = 0.0;
};

// A smooth lateral offset profile: d(s) = base + sum_i delta_i q((s - s_i) / L_i) with the
// minimum-jerk step q(u) = 10u^3 - 15u^4 + 6u^5 clamped to [0, 1].
class LateralProfile {
 public:
  struct Ramp {
    double s0 = 0.0;
    double length = 1.0;
    double delta = 0.0;
  };
  void Reset(double base) {
    base_ = base;
    ramps_.clear();
  }
  void AddRamp(double s0, double length, double delta) { ramps_.push_back({s0, length, delta}); }
  double Offset(double s) const;
  double Slope(double s) const;  // d'(s)
  // True when some ramp is in progress at s.
  bool Active(double s) const;
  // The offset once every ramp has finished.
  double Final() const;
  const std::vector<Ramp>& ramps() const { return ramps_; }
  // Drops finished ramps before s, folding them into the base.
  void Compact(double s);

 private:
  double base_ = 0.0;
  std::vector<Ramp> ramps_;
};

}  // namespace g2dp
