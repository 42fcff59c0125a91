#include "occupancy/cost_volume.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace g2dp {

bool GridSpec::IsValid(std::string* error) const {
  std::ostringstream why;
  if (size_x < 2 || size_y < 2) {
    why << "grid size must be at least 2 x 2, got " << size_x << " x " << size_y;
  } else if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    why << "resolution must be a positive number of metres, got " << resolution;
  } else if (!std::isfinite(origin_x) || !std::isfinite(origin_y)) {
    why << "origin must be finite, got (" << origin_x << ", " << origin_y << ")";
  } else if (static_cast<long long>(size_x) * size_y > (1LL << 28)) {
    why << "grid of " << size_x << " x " << size_y << " cells is too large";
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

CostVolume::CostVolume(GridSpec spec, int num_slices, double slice_dt)
    : spec_(spec), num_slices_(num_slices), slice_dt_(slice_dt) {
  std::string error;
  if (!spec_.IsValid(&error)) throw std::invalid_argument("CostVolume: " + error);
  if (num_slices < 1) {
    throw std::invalid_argument("CostVolume: num_slices must be >= 1, got " +
                                std::to_string(num_slices));
  }
  if (!(slice_dt > 0.0) || !std::isfinite(slice_dt)) {
    throw std::invalid_argument("CostVolume: slice_dt must be > 0, got " +
                                std::to_string(slice_dt));
  }
  data_ =
      std::make_shared<std::vector<float>>(static_cast<size_t>(num_slices) * spec_.cells(), 0.0f);
}

CostVolume::CostVolume(const CostVolume& other)
    : spec_(other.spec_),
      num_slices_(other.num_slices_),
      slice_dt_(other.slice_dt_),
      data_((other.ComputeAll(), std::make_shared<std::vector<float>>(*other.data_))),
      frame_(other.frame_),
      tau_offset_(other.tau_offset_) {}

CostVolume::CostVolume(const CostVolume& owner, ShareData)
    : spec_(owner.spec_),
      num_slices_(owner.num_slices_),
      slice_dt_(owner.slice_dt_),
      data_(owner.data_),
      deferred_(owner.deferred_) {}

void CostVolume::Defer(std::shared_ptr<DeferredSlices> source) {
  if (source == nullptr) {
    deferred_.reset();
    return;
  }
  auto d = std::make_shared<Deferred>();
  d->source = std::move(source);
  d->tiles_x = (spec_.size_x + kDeferredTile - 1) / kDeferredTile;
  d->tiles_y = (spec_.size_y + kDeferredTile - 1) / kDeferredTile;
  d->groups = (num_slices_ + kDeferredSlices - 1) / kDeferredSlices;
  d->done =
      std::vector<std::atomic<bool>>(static_cast<size_t>(d->groups) * d->tiles_y * d->tiles_x);
  deferred_ = std::move(d);
}

void CostVolume::ComputeBlock(Deferred& d, int group, int tile_i, int tile_j) const {
  std::atomic<bool>& done =
      d.done[(static_cast<size_t>(group) * d.tiles_y + tile_j) * d.tiles_x + tile_i];
  if (done.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(d.mutex);
  if (done.load(std::memory_order_relaxed)) return;
  const CellBlock block{
      group * kDeferredSlices + 1, std::min((group + 1) * kDeferredSlices, num_slices_) + 1,
      tile_i * kDeferredTile,      std::min((tile_i + 1) * kDeferredTile, spec_.size_x),
      tile_j * kDeferredTile,      std::min((tile_j + 1) * kDeferredTile, spec_.size_y)};
  d.source->Compute(block, data_->data());
  ++d.computed;
  done.store(true, std::memory_order_release);
}

void CostVolume::Prepare(int tau_first, int tau_last, int i_first, int i_last, int j_first,
                         int j_last) const {
  if (deferred_ == nullptr || deferred_->complete.load(std::memory_order_acquire)) return;
  Deferred& d = *deferred_;
  const int g0 = std::max(tau_first, 1) - 1, g1 = std::min(tau_last, num_slices_) - 1;
  const int i0 = std::max(i_first, 0), i1 = std::min(i_last, spec_.size_x - 1);
  const int j0 = std::max(j_first, 0), j1 = std::min(j_last, spec_.size_y - 1);
  if (g0 > g1 || i0 > i1 || j0 > j1) return;
  for (int g = g0 / kDeferredSlices; g <= g1 / kDeferredSlices; ++g) {
    for (int tj = j0 / kDeferredTile; tj <= j1 / kDeferredTile; ++tj) {
      for (int ti = i0 / kDeferredTile; ti <= i1 / kDeferredTile; ++ti) ComputeBlock(d, g, ti, tj);
    }
  }
}

void CostVolume::ComputeAll() const {
  if (deferred_ == nullptr || deferred_->complete.load(std::memory_order_acquire)) return;
  Deferred& d = *deferred_;
  for (int g = 0; g < d.groups; ++g) {
    for (int tj = 0; tj < d.tiles_y; ++tj) {
      for (int ti = 0; ti < d.tiles_x; ++ti) ComputeBlock(d, g, ti, tj);
    }
  }
  std::lock_guard<std::mutex> lock(d.mutex);
  d.complete.store(true, std::memory_order_release);
  d.source.reset();  // its buffers are no longer needed
}

CostVolume& CostVolume::operator=(const CostVolume& other) {
  if (this != &other) *this = CostVolume(other);
  return *this;
}

std::shared_ptr<CostVolume> CostVolume::Reframed(const Pose2& frame_in_data,
                                                 double seconds_later) const {
  if (!(seconds_later >= 0.0) || !std::isfinite(seconds_later)) {
    throw std::invalid_argument("CostVolume::Reframed: seconds_later must be >= 0, got " +
                                std::to_string(seconds_later));
  }
  std::shared_ptr<CostVolume> view(new CostVolume(*this, ShareData{}));
  view->frame_ = frame_in_data;
  view->tau_offset_ = seconds_later / slice_dt_;
  return view;
}

// Continuous cell coordinate fx = (x - origin_x) / res - 0.5 puts cell centres at integers; the
// stencil {i0, i0 + 1} is inside when fx is in [0, size_x - 1] (i0 = size_x - 2 at the far edge).
CostSample CostVolume::QuerySlice(int tau, double x, double y) const {
  assert(tau >= 1 && tau <= num_slices_);
  const double inv_res = 1.0 / spec_.resolution;
  const double fx = (x - spec_.origin_x) * inv_res - 0.5;
  const double fy = (y - spec_.origin_y) * inv_res - 0.5;
  const double max_x = spec_.size_x - 1;
  const double max_y = spec_.size_y - 1;
  if (!(fx >= 0.0 && fx <= max_x && fy >= 0.0 && fy <= max_y)) return CostSample{};
  const int i0 = std::min(static_cast<int>(fx), spec_.size_x - 2);
  const int j0 = std::min(static_cast<int>(fy), spec_.size_y - 2);
  const double a = fx - i0;
  const double b = fy - j0;
  Prepare(tau, tau, i0, i0 + 1, j0, j0 + 1);
  const float* row0 = prepared_slice(tau) + static_cast<size_t>(j0) * spec_.size_x + i0;
  const float* row1 = row0 + spec_.size_x;
  const double v00 = row0[0], v10 = row0[1], v01 = row1[0], v11 = row1[1];
  CostSample s;
  s.value = (1.0 - b) * ((1.0 - a) * v00 + a * v10) + b * ((1.0 - a) * v01 + a * v11);
  s.d_dx = ((1.0 - b) * (v10 - v00) + b * (v11 - v01)) * inv_res;
  s.d_dy = ((1.0 - a) * (v01 - v00) + a * (v11 - v10)) * inv_res;
  return s;
}

CostSample CostVolume::Query(double tau, double x, double y) const {
  if (!std::isfinite(tau) || !std::isfinite(x) || !std::isfinite(y)) {
    CostSample nan;
    nan.value = std::numeric_limits<double>::quiet_NaN();
    return nan;
  }
  if (!reframed()) return QueryData(tau, x, y);
  // p_A = R(f_theta) p + f, tau_A = tau + d; grad_B = R(f_theta)^T grad_A.
  const double c = std::cos(frame_.heading), s = std::sin(frame_.heading);
  CostSample out = QueryData(tau + tau_offset_, frame_.x + c * x - s * y, frame_.y + s * x + c * y);
  const double gx = out.d_dx, gy = out.d_dy;
  out.d_dx = c * gx + s * gy;
  out.d_dy = -s * gx + c * gy;
  return out;
}

CostSample CostVolume::QueryData(double tau, double x, double y) const {
  if (tau <= 1.0) return QuerySlice(1, x, y);
  if (tau >= num_slices_) return QuerySlice(num_slices_, x, y);
  const int t0 = static_cast<int>(tau);
  const double w = tau - t0;
  const CostSample s0 = QuerySlice(t0, x, y);
  if (w == 0.0) return s0;
  const CostSample s1 = QuerySlice(t0 + 1, x, y);
  CostSample s;
  s.value = (1.0 - w) * s0.value + w * s1.value;
  s.d_dx = (1.0 - w) * s0.d_dx + w * s1.d_dx;
  s.d_dy = (1.0 - w) * s0.d_dy + w * s1.d_dy;
  return s;
}

void FuseCostVolumeInto(const std::vector<float>& occupancy, const std::vector<float>& route_map,
                        double gamma, CostVolume* volume) {
  const size_t cells = volume->spec().cells();
  const size_t slices = volume->num_slices();
  if (occupancy.size() != cells * slices) {
    throw std::invalid_argument("FuseCostVolume: occupancy has " +
                                std::to_string(occupancy.size()) + " values, expected " +
                                std::to_string(cells * slices) + " (slices x cells)");
  }
  if (route_map.size() != cells) {
    throw std::invalid_argument("FuseCostVolume: route map has " +
                                std::to_string(route_map.size()) + " values, expected " +
                                std::to_string(cells));
  }
  if (!(gamma >= 0.0 && gamma <= 1.0)) {
    throw std::invalid_argument("FuseCostVolume: gamma must be in [0, 1], got " +
                                std::to_string(gamma));
  }
  const float* o = occupancy.data();
  const float* r = route_map.data();
  for (size_t tau = 1; tau <= slices; ++tau) {
    FuseCells(o + (tau - 1) * cells, r, gamma, cells, volume->slice(static_cast<int>(tau)));
  }
}

void FuseCells(const float* occupancy, const float* route_map, double gamma, size_t n, float* out) {
  const float g = static_cast<float>(gamma);
  const float h = static_cast<float>(1.0 - gamma);
  for (size_t c = 0; c < n; ++c) out[c] = g * occupancy[c] + h * route_map[c];
}

std::shared_ptr<const CostVolume> FuseCostVolume(const GridSpec& spec,
                                                 const std::vector<float>& occupancy,
                                                 int num_slices,
                                                 const std::vector<float>& route_map, double gamma,
                                                 double slice_dt) {
  auto volume = std::make_shared<CostVolume>(spec, num_slices, slice_dt);
  FuseCostVolumeInto(occupancy, route_map, gamma, volume.get());
  return volume;
}

}  // namespace g2dp
