// A bird's-eye-view canvas in world coordinates, for scenario renders, simulation logs, cost
// volumes and guidance figures. The view is an axis-aligned world rectangle centred at `center`;
// the world -> pixel map is
//   u = (x - x_min) / m_per_px,   v = (y_max - y) / m_per_px      (y up in the image)
// with x_min = cx - W/2 and y_max = cy + H/2, and drawing is anti-aliased.
//
//   BevCanvas::Options opt;
//   opt.center = {10, 0};
//   BevCanvas canvas(opt);
//   canvas.FillPolygon(lane.AsPolygon(), kLaneFill);
//   canvas.DrawBox(box, Color{200, 40, 40}, Color{0, 0, 0});
//   canvas.DrawScaleBar();
//   canvas.WritePng("out.png");
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/geometry.h"

namespace g2dp {

struct Color {
  unsigned char r = 0;
  unsigned char g = 0;
  unsigned char b = 0;
};

// Where a row-major float grid lies in the world: cell (row, col) has its centre at the local
// point (origin_x + col * col_step, origin_y + row * row_step) of the frame `frame`. An image-style
// ego-centric grid (row 0 at the top = +y) has row_step < 0.
struct GridPlacement {
  Pose2 frame;
  double origin_x = 0.0;
  double origin_y = 0.0;
  double col_step = 0.25;
  double row_step = -0.25;
};

struct HeatmapStyle {
  double min_value = 0.0;  // maps to the colour map's first colour
  double max_value = 1.0;  // and to its last
  int colormap = 2;        // an OpenCV cv::COLORMAP_* value (2 = JET)
  double alpha = 0.6;      // blend weight of the heatmap over the canvas
  // Cells with value <= this are not drawn (keeps the map visible under sparse costs).
  double transparent_below = -1e300;

  template <typename V>
  void Visit(V& v) {
    v("min_value", min_value, "value mapped to the first colour");
    v("max_value", max_value, "value mapped to the last colour");
    v("colormap", colormap, "OpenCV colour map id (cv::COLORMAP_*)");
    v("alpha", alpha, "blend weight in [0, 1]");
    v("transparent_below", transparent_below, "values at or below this are not drawn");
  }
  bool IsValid(std::string* error) const;
};

class BevCanvas {
 public:
  struct Options {
    Vec2 center = Vec2::Zero();  // world point at the image centre
    double width_m = 100.0;      // world extent shown, m
    double height_m = 100.0;
    double meters_per_pixel = 0.1;
    Color background{245, 245, 245};

    template <typename V>
    void Visit(V& v) {
      v("width_m", width_m, "world width shown (m)");
      v("height_m", height_m, "world height shown (m)");
      v("meters_per_pixel", meters_per_pixel, "resolution (m per pixel)");
    }
    bool IsValid(std::string* error) const;
  };

  // Throws std::invalid_argument when the options are invalid or the image would exceed
  // 8000 x 8000 pixels.
  explicit BevCanvas(const Options& options);

  cv::Point2d ToPixel(const Vec2& world) const;
  Vec2 ToWorld(const cv::Point2d& pixel) const;
  int width_px() const { return image_.cols; }
  int height_px() const { return image_.rows; }
  double meters_per_pixel() const { return options_.meters_per_pixel; }

  // Polygon filled with `color`, blended with weight `alpha` in [0, 1].
  void FillPolygon(const Polygon& polygon, Color color, double alpha = 1.0);
  void DrawPolygon(const Polygon& polygon, Color color, int thickness_px = 1);
  // Open polyline; `dash_m` > 0 draws dashes of that world length with equal gaps.
  void DrawPolyline(const std::vector<Vec2>& points, Color color, int thickness_px = 1,
                    double dash_m = 0.0);
  // Oriented box: filled (alpha), outlined, and a tick from the centre to the front edge.
  void DrawBox(const OrientedBox& box, Color fill, Color outline, double alpha = 1.0,
               int thickness_px = 1);
  void DrawArrow(const Vec2& from, const Vec2& to, Color color, int thickness_px = 1);
  void DrawCircle(const Vec2& center, double radius_px, Color color, bool filled = true);
  // Text with its bottom-left corner at a world point / at a pixel.
  void DrawText(const Vec2& world, const std::string& text, Color color, double scale = 0.5);
  void DrawTextAtPixel(const cv::Point2d& pixel, const std::string& text, Color color,
                       double scale = 0.5, bool with_background = false);
  // A bar of a round length (1, 2 or 5 x 10^k m, about a fifth of the width) bottom left.
  void DrawScaleBar(Color color = Color{30, 30, 30});
  // Blends a rows x cols float grid placed by `placement`, nearest cell per pixel.
  void DrawHeatmap(const float* values, int rows, int cols, const GridPlacement& placement,
                   const HeatmapStyle& style);
  // A vertical colour bar with min/max labels at the right edge.
  void DrawColorBar(const HeatmapStyle& style, const std::string& label);

  const cv::Mat& image() const { return image_; }  // 8-bit BGR
  // Throws std::runtime_error naming the path when the PNG cannot be written.
  void WritePng(const std::string& path) const;

 private:
  std::vector<cv::Point> ToPixels(const std::vector<Vec2>& points) const;
  Options options_;
  double x_min_ = 0.0;
  double y_max_ = 0.0;
  cv::Mat image_;
};

// The scale-bar length chosen for a view `width_m` wide: the largest of 1, 2, 5 x 10^k <= w / 5.
double ScaleBarLength(double width_m);

}  // namespace g2dp
