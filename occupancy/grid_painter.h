// Draws global-frame geometry into ego-centric float rasters laid out like CostVolume slices
// (row j along y, column i along x, cell (i, j) centred at GridSpec::CellCenterX(i),
// CellCenterY(j)).
//
// A global point p maps to the ego frame q = ToLocal(ego, p) and then to the continuous pixel
// coordinate (u, v) = ((q.x - origin_x) / res - 0.5, (q.y - origin_y) / res - 0.5), at which
// OpenCV places pixel centres on integers.
//
// Areas (FillPolygon, FillBox) are filled exactly: a cell is set iff its centre lies inside the
// polygon by the even-odd rule (half-open: u in [u_left, u_right), rows likewise), computed by a
// scanline over the cell-centre rows in double precision (each row visits only the edges that
// cross it, from a list sorted by first row: O(n log n + crossings) per polygon). cv::fillPoly is
// not used for areas because it also paints the rounded outline, inflating every footprint by up to
// a cell, which would bias the occupancy labels. Lines (DrawPolyline, DrawSegment) are drawn by
// cv::polylines / cv::line with `shift_bits` fractional bits (vertices rounded to 1 / 2^shift_bits
// of a cell), leaving out the segments that lie too far outside the grid to paint a cell.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/geometry.h"
#include "occupancy/cost_volume.h"

namespace g2dp {

class GridPainter {
 public:
  GridPainter(const GridSpec& grid, const Pose2& ego, int shift_bits);

  const GridSpec& grid() const { return grid_; }
  const Pose2& ego() const { return ego_; }
  // A float image header over `data` (size_y rows x size_x columns), no copy.
  cv::Mat Wrap(float* data) const { return cv::Mat(grid_.size_y, grid_.size_x, CV_32F, data); }

  // Continuous pixel coordinate of a global point (see above) and its fixed-point version.
  cv::Point2d ToPixel(const Vec2& global) const;
  cv::Point ToFixed(const Vec2& global) const;
  // True when a global-frame disc (centre, radius) may touch the grid.
  bool MayTouch(const Vec2& center, double radius) const;
  // True when the axis-aligned global bounding box of `points` (grown by `margin`) may touch it.
  bool MayTouch(const std::vector<Vec2>& points, double margin) const;

  void FillPolygon(cv::Mat& image, const Polygon& global, double value);
  void FillBox(cv::Mat& image, const OrientedBox& box, double value);
  // The same for a polygon already in continuous pixel coordinates.
  void FillPixelPolygon(cv::Mat& image, const std::vector<cv::Point2d>& polygon, float value);
  // Open polyline of thickness `thickness_m` metres (at least one cell).
  void DrawPolyline(cv::Mat& image, const std::vector<Vec2>& global, double value,
                    double thickness_m);
  void DrawSegment(cv::Mat& image, const Vec2& a, const Vec2& b, double value, double thickness_m);

 private:
  int ThicknessPixels(double thickness_m) const;
  // False when a line of `thickness` pixels between fixed-point a and b paints no cell.
  bool SegmentMayTouch(const cv::Point& a, const cv::Point& b, int thickness) const;
  GridSpec grid_;
  Pose2 ego_;
  int shift_bits_;
  double scale_;  // 2^shift_bits
  double cos_, sin_;
  Vec2 grid_center_global_;
  double grid_radius_;
  std::vector<cv::Point> points_;    // scratch, reused
  std::vector<cv::Point2d> pixels_;  // scratch, reused
  std::vector<double> crossings_;    // scratch, reused
  struct Edge {
    int first_row, last_row;  // the cell-centre rows the edge crosses
    int index;                // edge index..index + 1 of the polygon
  };
  std::vector<Edge> edges_, active_;  // scratch, reused
};

}  // namespace g2dp
