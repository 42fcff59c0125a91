// The spatio-temporal cost volume psi_tau(x, y), tau = 1..T, in the ego frame of one planning
// call (x forward, y left, origin at the rear axle), shared read-only by guidance and refiners as
// std::shared_ptr<const CostVolume>.
//
//   psi_tau = gamma * O_tau + (1 - gamma) * R          (paper eq. fused-cost-grid)
//
// Grid geometry: cell (i, j), i along x in [0, size_x), j along y in [0, size_y), has its centre
// at (origin_x + (i + 0.5) res, origin_y + (j + 0.5) res). Slice tau is stored row-major with
// j as the row: data[(tau - 1) * size_y * size_x + j * size_x + i].
//
// Queries: bilinear interpolation between the four surrounding cell centres, returning the value
// and its spatial gradient from one call. A query whose four-cell stencil is not inside the grid
// (closer than half a cell to the border, or outside) returns cost 1 with zero gradient: the
// outside is treated as unknown and maximally costly, and no memory outside the grid is read.
// Fractional tau interpolates linearly between slices floor(tau) and ceil(tau), clamped to [1, T].
// Non-finite tau, x or y return a NaN value with zero gradient, so callers' finiteness checks fire.
//
// Reuse in a later frame (CostVolumeBuilder's refresh_calls): a volume predicted at call A, in
// A's ego frame, serves a later call B as a view that shares A's slices and carries B's frame in
// A's: the relative pose F = (f_x, f_y, f_theta) of B's ego in A's ego frame and the slice offset
// d = (t_B - t_A) / slice_dt. A query (tau, p) in B's frame reads the data at
//
//   p_A = R(f_theta) p + (f_x, f_y),   tau_A = tau + d   (clamped to [1, T] as above: slices past
//                                                         the horizon hold the last one),
//
// and its gradient is rotated back, grad_B psi = R(f_theta)^T grad_A psi (exact for the stored
// field; the approximation is that the field predicted at A is the one of B). A volume built in
// its own frame has F = 0 and d = 0 and answers queries as described above.
//
// Deferred values (Defer): a volume may leave its values to a DeferredSlices source that computes
// them block by block on first read - blocks of kDeferredTile x kDeferredTile cells and
// kDeferredSlices consecutive slices - so that a call computes only the part of the volume its
// plans read (guidance reads a few of its 676 blocks). Every read computes what it needs first:
// slice() and At() the whole volume, Query() its stencil's blocks, Prepare() the blocks of a cell
// box; prepared_slice() reads without computing, for callers that ran Prepare(). A source's value
// of a cell may not depend on which block asked for it, so a deferred volume reads as the same
// field as one computed in full. Computing is guarded by a mutex; reads of computed blocks take
// no lock.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/geometry.h"

namespace g2dp {

struct GridSpec {
  int size_x = 200;         // cells along x (forward)
  int size_y = 200;         // cells along y (left)
  double resolution = 0.5;  // m per cell
  double origin_x = -50.0;  // ego-frame x of the grid's lower edge
  double origin_y = -50.0;  // ego-frame y of the grid's lower edge

  template <typename V>
  void Visit(V& v) {
    v("size_x", size_x, "cells along x (forward)");
    v("size_y", size_y, "cells along y (left)");
    v("resolution", resolution, "metres per cell");
    v("origin_x", origin_x, "ego-frame x (m) of the grid's lower edge");
    v("origin_y", origin_y, "ego-frame y (m) of the grid's lower edge");
  }

  int cells() const { return size_x * size_y; }
  double CellCenterX(int i) const { return origin_x + (i + 0.5) * resolution; }
  double CellCenterY(int j) const { return origin_y + (j + 0.5) * resolution; }
  bool IsValid(std::string* error) const;
};

// A value and its gradient d/dx, d/dy (per metre) at one query point.
struct CostSample {
  double value = 1.0;
  double d_dx = 0.0;
  double d_dy = 0.0;
};

// A box of a volume: slices [tau_begin, tau_end) (1-based) and cells i in [i_begin, i_end),
// j in [j_begin, j_end).
struct CellBlock {
  int tau_begin, tau_end, i_begin, i_end, j_begin, j_end;
};

// The source of a deferred volume's values (see above).
class DeferredSlices {
 public:
  virtual ~DeferredSlices() = default;
  // Writes the block's values into `data` (the volume's layout; nothing outside the block).
  virtual void Compute(const CellBlock& block, float* data) = 0;
};

class CostVolume {
 public:
  static constexpr int kDeferredTile = 16;   // cells per side of a deferred block
  static constexpr int kDeferredSlices = 8;  // slices per deferred block

  // T slices spaced slice_dt seconds apart; slice tau is at time tau * slice_dt after the call.
  CostVolume(GridSpec spec, int num_slices, double slice_dt);
  // Copies own their slices (deep copy); only Reframed() shares them.
  CostVolume(const CostVolume& other);
  CostVolume& operator=(const CostVolume& other);
  CostVolume(CostVolume&&) = default;
  CostVolume& operator=(CostVolume&&) = default;

  const GridSpec& spec() const { return spec_; }
  int num_slices() const { return num_slices_; }
  double slice_dt() const { return slice_dt_; }
  // Mutable / read-only access to slice tau (1-based), the whole volume computed first when its
  // values are deferred. Slices are in the data's frame (see frame()); a view from Reframed()
  // writes through to the shared data.
  float* slice(int tau) {
    ComputeAll();
    return prepared_slice(tau);
  }
  const float* slice(int tau) const {
    ComputeAll();
    return prepared_slice(tau);
  }
  float At(int tau, int i, int j) const { return slice(tau)[j * spec_.size_x + i]; }

  // Values computed by `source` on first read (above), replacing the current ones; null drops a
  // pending source without computing it. Views from Reframed() share the source.
  void Defer(std::shared_ptr<DeferredSlices> source);
  // Whether some values are still left to a source.
  bool deferred() const { return deferred_ != nullptr && !deferred_->complete.load(); }
  // Computes the blocks of slices [tau_first, tau_last] over cells [i_first, i_last] x
  // [j_first, j_last] (clamped to the volume) that are not yet computed.
  void Prepare(int tau_first, int tau_last, int i_first, int i_last, int j_first, int j_last) const;
  void ComputeAll() const;
  // Blocks computed so far by the source (0 without one).
  int computed_blocks() const { return deferred_ ? deferred_->computed.load() : 0; }
  // Slice tau without computing anything: valid where Prepare() or ComputeAll() ran.
  const float* prepared_slice(int tau) const {
    return data_->data() + static_cast<size_t>(tau - 1) * spec_.cells();
  }
  float* prepared_slice(int tau) {
    return data_->data() + static_cast<size_t>(tau - 1) * spec_.cells();
  }

  // The query frame in the data's frame, F above (identity for a fresh volume), and the slice
  // offset d >= 0 (0 for a fresh volume).
  const Pose2& frame() const { return frame_; }
  double tau_offset() const { return tau_offset_; }
  bool reframed() const {
    return tau_offset_ != 0.0 || frame_.x != 0.0 || frame_.y != 0.0 || frame_.heading != 0.0;
  }
  // A view of these slices (shared, not copied) queried from a frame whose pose in the data's
  // frame is `frame_in_data`, `seconds_later` s after the data's call (F and d = seconds_later /
  // slice_dt above). Throws std::invalid_argument when seconds_later is negative or non-finite.
  std::shared_ptr<CostVolume> Reframed(const Pose2& frame_in_data, double seconds_later) const;
  // Whether another volume (a view from Reframed) shares these slices.
  bool SharesData() const { return data_.use_count() > 1; }

  // Bilinear value and gradient of slice `tau` (fractional allowed, see above) at ego-frame (x, y)
  // of the query frame (the data's frame moved by frame() and tau_offset(), see above).
  CostSample Query(double tau, double x, double y) const;
  // The same at time t seconds after the planning call (tau = t / slice_dt).
  CostSample QueryAtTime(double t, double x, double y) const { return Query(t / slice_dt_, x, y); }

 private:
  struct ShareData {};
  CostVolume(const CostVolume& owner, ShareData);  // shares owner's slices
  CostSample QuerySlice(int tau, double x, double y) const;
  CostSample QueryData(double tau, double x, double y) const;  // in the data's frame
  GridSpec spec_;
  int num_slices_;
  double slice_dt_;
  struct Deferred {
    std::shared_ptr<DeferredSlices> source;
    int tiles_x = 0, tiles_y = 0, groups = 0;
    std::vector<std::atomic<bool>> done;  // per block: (group * tiles_y + tile_j) * tiles_x + i
    std::atomic<bool> complete{false};
    std::atomic<int> computed{0};
    std::mutex mutex;
  };
  void ComputeBlock(Deferred& d, int group, int tile_i, int tile_j) const;
  std::shared_ptr<std::vector<float>> data_;
  std::shared_ptr<Deferred> deferred_;  // null: every value is computed
  Pose2 frame_;
  double tau_offset_ = 0.0;
};

// psi_tau = gamma O_tau + (1 - gamma) R for every slice of `volume` (its spec and slice count),
// in place, allocating nothing. Throws std::invalid_argument on wrong sizes or gamma outside [0,
// 1].
void FuseCostVolumeInto(const std::vector<float>& occupancy, const std::vector<float>& route_map,
                        double gamma, CostVolume* volume);

// out[c] = gamma O[c] + (1 - gamma) R[c] for n cells, in float: the arithmetic of every fusion, so
// that a volume fused block by block holds the same values as one fused at once.
void FuseCells(const float* occupancy, const float* route_map, double gamma, size_t n, float* out);

// psi_tau = gamma O_tau + (1 - gamma) R for every slice. `occupancy` holds T slices laid out as
// CostVolume's data, `route_map` one slice; both on `spec`.
std::shared_ptr<const CostVolume> FuseCostVolume(const GridSpec& spec,
                                                 const std::vector<float>& occupancy,
                                                 int num_slices,
                                                 const std::vector<float>& route_map, double gamma,
                                                 double slice_dt);

}  // namespace g2dp
