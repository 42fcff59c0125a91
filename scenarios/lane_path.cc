// Lane paths and lateral profiles (see lane_path.h).
#include "scenarios/lane_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace g2dp {

LanePath::LanePath(const Map& map, const std::vector<int>& lane_ids) {
  std::vector<Vec2> raw;
  std::vector<double> raw_s;
  std::vector<LaneSpan> spans;
  double s = 0.0;
  for (int id : lane_ids) {
    const Lane* lane = map.FindLane(id);
    if (lane == nullptr || lane->centerline.empty()) continue;
    LaneSpan span{id, s, s};
    for (const Vec2& p : lane->centerline.points()) {
      if (!raw.empty()) {
        const double step = (p - raw.back()).norm();
        if (step < 1e-6) continue;
        s += step;
      }
      raw.push_back(p);
      raw_s.push_back(s);
    }
    span.s_end = s;
    spans.push_back(span);
  }
  if (raw.size() < 2) return;
  const Polyline line(raw);
  length_ = line.length();
  const int count = std::max(2, static_cast<int>(std::ceil(length_ / kStep)) + 1);
  points_ = line.Resample(count);
  const double step = length_ / (count - 1);
  heading_.resize(count);
  for (int i = 0; i < count; ++i) {
    const int a = std::max(0, i - 1);
    const int b = std::min(count - 1, i + 1);
    const Vec2 d = points_[b] - points_[a];
    heading_[i] = std::atan2(d.y(), d.x());
  }
  // Curvature from heading differences over +-2 m, then averaged over +-2 m.
  const int half = std::max(1, static_cast<int>(std::lround(2.0 / step)));
  std::vector<double> raw_k(count, 0.0);
  for (int i = 0; i < count; ++i) {
    const int a = std::max(0, i - half);
    const int b = std::min(count - 1, i + half);
    if (b > a) raw_k[i] = WrapAngle(heading_[b] - heading_[a]) / ((b - a) * step);
  }
  curvature_.assign(count, 0.0);
  for (int i = 0; i < count; ++i) {
    double sum = 0.0;
    int n = 0;
    for (int j = std::max(0, i - half); j <= std::min(count - 1, i + half); ++j, ++n)
      sum += raw_k[j];
    curvature_[i] = sum / n;
  }
  // Span boundaries are in the raw arc length; rescale to the resampled length.
  const double scale = raw_s.back() > 0.0 ? length_ / raw_s.back() : 1.0;
  for (LaneSpan& span : spans) {
    span.s_begin *= scale;
    span.s_end *= scale;
  }
  spans_ = std::move(spans);
}

std::vector<int> LanePath::lane_ids() const {
  std::vector<int> ids;
  for (const LaneSpan& span : spans_) ids.push_back(span.lane_id);
  return ids;
}

double LanePath::Interp(const std::vector<double>& values, double s) const {
  const int n = static_cast<int>(values.size());
  const double step = length_ / (n - 1);
  const double u = std::clamp(s, 0.0, length_) / step;
  const int i = std::min(n - 2, static_cast<int>(u));
  const double t = u - i;
  return values[i] + t * (values[i + 1] - values[i]);
}

Vec2 LanePath::PointAt(double s) const {
  const int n = static_cast<int>(points_.size());
  const double step = length_ / (n - 1);
  if (s <= 0.0) return points_[0] + s * Vec2(std::cos(heading_[0]), std::sin(heading_[0]));
  if (s >= length_) {
    return points_[n - 1] +
           (s - length_) * Vec2(std::cos(heading_[n - 1]), std::sin(heading_[n - 1]));
  }
  const double u = s / step;
  const int i = std::min(n - 2, static_cast<int>(u));
  const double t = u - i;
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

double LanePath::HeadingAt(double s) const {
  const int n = static_cast<int>(heading_.size());
  const double step = length_ / (n - 1);
  const double u = std::clamp(s, 0.0, length_) / step;
  const int i = std::min(n - 2, static_cast<int>(u));
  const double t = u - i;
  return heading_[i] + t * WrapAngle(heading_[i + 1] - heading_[i]);
}

double LanePath::CurvatureAt(double s) const { return Interp(curvature_, s); }

Vec2 LanePath::NormalAt(double s) const {
  const double h = HeadingAt(s);
  return {-std::sin(h), std::cos(h)};
}

Vec2 LanePath::Position(double s, double d) const { return PointAt(s) + d * NormalAt(s); }

int LanePath::SpanAt(double s) const {
  for (size_t i = 0; i < spans_.size(); ++i) {
    if (s < spans_[i].s_end) return static_cast<int>(i);
  }
  return static_cast<int>(spans_.size()) - 1;
}

int LanePath::LaneAt(double s) const {
  if (s < 0.0 || s > length_ || spans_.empty()) return -1;
  return spans_[SpanAt(s)].lane_id;
}

bool LanePath::Project(const Vec2& p, double s_min, double s_max, double* s, double* d) const {
  const int n = static_cast<int>(points_.size());
  if (n < 2) return false;
  const double step = length_ / (n - 1);
  const int i0 = std::max(0, static_cast<int>(std::floor(s_min / step)));
  const int i1 = std::min(n - 1, static_cast<int>(std::ceil(s_max / step)));
  if (i1 < i0) return false;
  // Coarse scan every 4 samples, then a fine scan around the best.
  int best = i0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i = i0; i <= i1; i += 4) {
    const double d2 = (points_[i] - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  const int lo = std::max(i0, best - 4);
  const int hi = std::min(i1, best + 4);
  for (int i = lo; i <= hi; ++i) {
    const double d2 = (points_[i] - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  const Vec2 dir(std::cos(heading_[best]), std::sin(heading_[best]));
  const Vec2 rel = p - points_[best];
  double along = rel.dot(dir);
  along = std::clamp(along, -step, step);
  *s = std::clamp(best * step + along, 0.0, length_);
  *d = dir.x() * rel.y() - dir.y() * rel.x();
  return true;
}

namespace {
double Step(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}
double StepSlope(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 30.0 * u * u * (1.0 - u) * (1.0 - u);
}
}  // namespace

double LateralProfile::Offset(double s) const {
  double d = base_;
  for (const Ramp& r : ramps_) d += r.delta * Step((s - r.s0) / r.length);
  return d;
}

double LateralProfile::Slope(double s) const {
  double slope = 0.0;
  for (const Ramp& r : ramps_) slope += r.delta * StepSlope((s - r.s0) / r.length) / r.length;
  return slope;
}

bool LateralProfile::Active(double s) const {
  for (const Ramp& r : ramps_) {
    if (s >= r.s0 && s < r.s0 + r.length) return true;
  }
  return false;
}

double LateralProfile::Final() const {
  double d = base_;
  for (const Ramp& r : ramps_) d += r.delta;
  return d;
}

void LateralProfile::Compact(double s) {
  std::vector<Ramp> keep;
  for (const Ramp& r : ramps_) {
    if (r.s0 + r.length < s) {
      base_ += r.delta;
    } else {
      keep.push_back(r);
    }
  }
  ramps_ = std::move(keep);
}

}  // namespace g2dp
