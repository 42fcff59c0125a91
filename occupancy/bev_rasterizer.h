// Ego-centric BEV input rasters of the occupancy network (paper section III.B):
//
//   dynamic history P in R^{C_dyn x T_hist x H x W}: footprints of the observed agents, one channel
//     per AgentType (vehicle, pedestrian, bicycle, static object), at T_hist history instants
//     t_k = -(T_hist - 1 - k) * history_stride * dt, k = 0..T_hist-1 (k = T_hist-1 is now);
//   static map M in R^{C_stat x H x W}: the channels of StaticChannel below.
//
// Frame: the grid is in the ego frame of the current step (x forward, y left, origin at the rear
// axle), laid out like CostVolume slices (row j along y, column i along x); see GridPainter for
// the sub-pixel mapping (areas exact at cell centres, lines through cv::polylines with shift bits).
// Values are 1 where a footprint / area / line covers a cell's centre, 0 elsewhere, except the
// direction channels, which hold cos and sin of the lane heading relative to the ego heading on a
// band of the lane's width around each centreline (0 off lanes).
//
// Default grid: 200 x 200 at 0.5 m (100 m x 100 m, ego in the centre), chosen for 2 CPU cores;
// the paper's 400 x 400 at 0.25 m is the same area at twice the resolution. The cost of P + M at
// both (occupancy_bench BM_RasterizeBev): docs/occupancy.md, "Costs".
#pragma once

#include <string>
#include <vector>

#include "core/planner.h"
#include "occupancy/cost_volume.h"

namespace g2dp {

constexpr int kNumDynamicChannels = 4;  // indexed by static_cast<int>(AgentType)

enum StaticChannel {
  kDrivableArea = 0,    // drivable-area polygons and every lane / connector polygon
  kLaneCenterline = 1,  // lane and connector centrelines, one cell wide
  kLaneDirectionCos = 2,
  kLaneDirectionSin = 3,
  kLaneBoundary = 4,  // left and right lane boundaries, one cell wide
  kCrosswalk = 5,
  kRoute = 6,        // polygons of the route's lanes
  kRedStopLine = 7,  // stop lines of lanes whose light is red now
  kNumStaticChannels = 8,
};
const char* StaticChannelName(int channel);

struct BevRasterOptions {
  GridSpec grid;
  int history_frames = 5;   // T_hist
  int history_stride = 5;   // scenario frames between history rasters (0.5 s at 10 Hz): 2 s
  int shift_bits = 3;       // fractional bits of line vertices (1/8 cell); areas are exact
  double line_width = 0.0;  // m, centreline / boundary / stop-line width; 0 means one cell

  template <typename V>
  void Visit(V& v) {
    v("grid", grid, "BEV grid in the ego frame");
    v("history_frames", history_frames, "T_hist: number of dynamic-history rasters");
    v("history_stride", history_stride, "scenario frames between history rasters");
    v("shift_bits", shift_bits, "sub-pixel bits of rasterised line vertices (0..8)");
    v("line_width", line_width, "width (m) of rasterised lines; 0 = one cell");
  }
  bool IsValid(std::string* error) const;
  int DynamicPlanes() const { return kNumDynamicChannels * history_frames; }
};

// Rasters of one step. Planes are laid out [channel][history][j][i] and [channel][j][i].
struct BevRasters {
  GridSpec grid;
  int history_frames = 0;
  std::vector<float> dynamic_history;  // C_dyn * T_hist * cells
  std::vector<float> static_map;       // C_stat * cells

  float* DynamicPlane(int channel, int k) {
    return dynamic_history.data() +
           static_cast<size_t>(channel * history_frames + k) * grid.cells();
  }
  const float* DynamicPlane(int channel, int k) const {
    return dynamic_history.data() +
           static_cast<size_t>(channel * history_frames + k) * grid.cells();
  }
  float* StaticPlane(int channel) {
    return static_map.data() + static_cast<size_t>(channel) * grid.cells();
  }
  const float* StaticPlane(int channel) const {
    return static_map.data() + static_cast<size_t>(channel) * grid.cells();
  }
  float DynamicAt(int channel, int k, int i, int j) const {
    return DynamicPlane(channel, k)[j * grid.size_x + i];
  }
  float StaticAt(int channel, int i, int j) const {
    return StaticPlane(channel)[j * grid.size_x + i];
  }
};

class BevRasterizer {
 public:
  explicit BevRasterizer(BevRasterOptions options);  // throws std::invalid_argument if invalid
  const BevRasterOptions& options() const { return options_; }

  // Fills P and M for the step; `out`'s buffers are sized on first use and reused afterwards.
  // Requires input.map (M is left zero without it).
  void Rasterize(const PlannerInput& input, BevRasters* out) const;
  void RasterizeDynamic(const PlannerInput& input, BevRasters* out) const;
  void RasterizeStatic(const PlannerInput& input, BevRasters* out) const;
  // The same planes written in place: DynamicPlanes() dynamic planes, then kNumStaticChannels
  // static ones, each grid.cells() floats (the U-Net's input layout, unet_model.h).
  void RasterizeInto(const PlannerInput& input, float* planes) const;

 private:
  // Into DynamicPlanes() planes at `dynamic`, kNumStaticChannels planes at `static_planes`.
  void DynamicInto(const PlannerInput& input, float* dynamic) const;
  void StaticInto(const PlannerInput& input, float* static_planes) const;

  BevRasterOptions options_;
};

}  // namespace g2dp
