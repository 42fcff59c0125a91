// Bird's-eye-view canvas (see bev_canvas.h).
#include "experiments/viz/bev_canvas.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

constexpr int kShift = 3;  // sub-pixel bits for OpenCV drawing
constexpr double kSubPixel = 1 << kShift;
constexpr int kMaxPixels = 8000;

cv::Scalar Bgr(Color c) { return cv::Scalar(c.b, c.g, c.r); }

std::string FormatValue(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

}  // namespace

bool HeatmapStyle::IsValid(std::string* error) const {
  if (!(max_value > min_value)) {
    *error = "max_value must exceed min_value";
    return false;
  }
  if (alpha < 0.0 || alpha > 1.0) {
    *error = "alpha must be in [0, 1]";
    return false;
  }
  return true;
}

bool BevCanvas::Options::IsValid(std::string* error) const {
  if (!(width_m > 0.0 && height_m > 0.0 && meters_per_pixel > 0.0)) {
    *error = "width_m, height_m and meters_per_pixel must be positive";
    return false;
  }
  if (width_m / meters_per_pixel > kMaxPixels || height_m / meters_per_pixel > kMaxPixels) {
    *error = "the image would exceed " + std::to_string(kMaxPixels) + " pixels on a side";
    return false;
  }
  return true;
}

BevCanvas::BevCanvas(const Options& options) : options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("BevCanvas: " + error);
  const int cols =
      std::max(1, static_cast<int>(std::lround(options.width_m / options.meters_per_pixel)));
  const int rows =
      std::max(1, static_cast<int>(std::lround(options.height_m / options.meters_per_pixel)));
  x_min_ = options.center.x() - 0.5 * cols * options.meters_per_pixel;
  y_max_ = options.center.y() + 0.5 * rows * options.meters_per_pixel;
  image_ = cv::Mat(rows, cols, CV_8UC3, Bgr(options.background));
}

cv::Point2d BevCanvas::ToPixel(const Vec2& world) const {
  return {(world.x() - x_min_) / options_.meters_per_pixel,
          (y_max_ - world.y()) / options_.meters_per_pixel};
}

Vec2 BevCanvas::ToWorld(const cv::Point2d& pixel) const {
  return {x_min_ + pixel.x * options_.meters_per_pixel,
          y_max_ - pixel.y * options_.meters_per_pixel};
}

std::vector<cv::Point> BevCanvas::ToPixels(const std::vector<Vec2>& points) const {
  std::vector<cv::Point> out;
  out.reserve(points.size());
  for (const Vec2& p : points) {
    const cv::Point2d q = ToPixel(p);
    // Clamp far-away points so that fixed-point coordinates cannot overflow.
    const double limit = 4.0 * kMaxPixels;
    out.emplace_back(static_cast<int>(std::lround(std::clamp(q.x, -limit, limit) * kSubPixel)),
                     static_cast<int>(std::lround(std::clamp(q.y, -limit, limit) * kSubPixel)));
  }
  return out;
}

void BevCanvas::FillPolygon(const Polygon& polygon, Color color, double alpha) {
  if (polygon.size() < 3 || alpha <= 0.0) return;
  const std::vector<std::vector<cv::Point>> contours = {ToPixels(polygon)};
  if (alpha >= 1.0) {
    cv::fillPoly(image_, contours, Bgr(color), cv::LINE_AA, kShift);
    return;
  }
  cv::Rect box = cv::boundingRect(contours[0]);
  box = cv::Rect(box.x >> kShift, box.y >> kShift, (box.width >> kShift) + 2,
                 (box.height >> kShift) + 2) &
        cv::Rect(0, 0, image_.cols, image_.rows);
  if (box.empty()) return;
  cv::Mat roi = image_(box);
  cv::Mat layer = roi.clone();
  const cv::Point offset(-box.x * static_cast<int>(kSubPixel),
                         -box.y * static_cast<int>(kSubPixel));
  cv::fillPoly(layer, contours, Bgr(color), cv::LINE_AA, kShift, offset);
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, roi);
}

void BevCanvas::DrawPolygon(const Polygon& polygon, Color color, int thickness_px) {
  if (polygon.size() < 2) return;
  const std::vector<std::vector<cv::Point>> contours = {ToPixels(polygon)};
  cv::polylines(image_, contours, true, Bgr(color), thickness_px, cv::LINE_AA, kShift);
}

void BevCanvas::DrawPolyline(const std::vector<Vec2>& points, Color color, int thickness_px,
                             double dash_m) {
  if (points.size() < 2) return;
  if (dash_m <= 0.0) {
    const std::vector<std::vector<cv::Point>> lines = {ToPixels(points)};
    cv::polylines(image_, lines, false, Bgr(color), thickness_px, cv::LINE_AA, kShift);
    return;
  }
  const Polyline line(points);
  for (double s = 0.0; s < line.length(); s += 2.0 * dash_m) {
    const Polyline piece = line.Slice(s, std::min(s + dash_m, line.length()));
    if (!piece.empty()) DrawPolyline(piece.points(), color, thickness_px);
  }
}

void BevCanvas::DrawBox(const OrientedBox& box, Color fill, Color outline, double alpha,
                        int thickness_px) {
  const Polygon corners = box.AsPolygon();
  FillPolygon(corners, fill, alpha);
  DrawPolygon(corners, outline, thickness_px);
  const Vec2 front = box.center + 0.5 * box.length * box.Forward();
  DrawPolyline({box.center, front}, outline, thickness_px);
}

void BevCanvas::DrawArrow(const Vec2& from, const Vec2& to, Color color, int thickness_px) {
  const std::vector<cv::Point> p = ToPixels({from, to});
  const double length_px = std::hypot(p[1].x - p[0].x, p[1].y - p[0].y) / kSubPixel;
  const double tip = length_px > 0 ? std::min(0.3, 8.0 / length_px) : 0.3;
  cv::arrowedLine(image_, p[0], p[1], Bgr(color), thickness_px, cv::LINE_AA, kShift, tip);
}

void BevCanvas::DrawCircle(const Vec2& center, double radius_px, Color color, bool filled) {
  const cv::Point c = ToPixels({center})[0];
  cv::circle(image_, c, static_cast<int>(std::lround(radius_px * kSubPixel)), Bgr(color),
             filled ? cv::FILLED : 1, cv::LINE_AA, kShift);
}

void BevCanvas::DrawText(const Vec2& world, const std::string& text, Color color, double scale) {
  DrawTextAtPixel(ToPixel(world), text, color, scale);
}

void BevCanvas::DrawTextAtPixel(const cv::Point2d& pixel, const std::string& text, Color color,
                                double scale, bool with_background) {
  const cv::Point origin(static_cast<int>(std::lround(pixel.x)),
                         static_cast<int>(std::lround(pixel.y)));
  if (with_background) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    const cv::Rect box(origin.x - 2, origin.y - size.height - 2, size.width + 4,
                       size.height + baseline + 4);
    cv::rectangle(image_, box, cv::Scalar(255, 255, 255), cv::FILLED);
  }
  cv::putText(image_, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, Bgr(color), 1, cv::LINE_AA);
}

double ScaleBarLength(double width_m) {
  const double target = width_m / 5.0;
  double best = 1e-3;
  for (double decade = 1e-3; decade <= 1e6; decade *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (m * decade <= target) best = m * decade;
    }
  }
  return best;
}

void BevCanvas::DrawScaleBar(Color color) {
  const double length_m = ScaleBarLength(image_.cols * options_.meters_per_pixel);
  const double length_px = length_m / options_.meters_per_pixel;
  const cv::Point2d a(15.0, image_.rows - 15.0);
  const cv::Point2d b(15.0 + length_px, image_.rows - 15.0);
  const Color white{255, 255, 255};
  cv::rectangle(image_, cv::Point2d(a.x - 6, a.y - 24), cv::Point2d(b.x + 6, a.y + 8), Bgr(white),
                cv::FILLED);
  cv::line(image_, a, b, Bgr(color), 3);
  cv::line(image_, a + cv::Point2d(0, -6), a + cv::Point2d(0, 6), Bgr(color), 2);
  cv::line(image_, b + cv::Point2d(0, -6), b + cv::Point2d(0, 6), Bgr(color), 2);
  DrawTextAtPixel(a + cv::Point2d(0, -10), FormatValue(length_m) + " m", color, 0.45);
}

void BevCanvas::DrawHeatmap(const float* values, int rows, int cols, const GridPlacement& placement,
                            const HeatmapStyle& style) {
  std::string error;
  if (!style.IsValid(&error)) throw std::invalid_argument("HeatmapStyle: " + error);
  if (rows <= 0 || cols <= 0 || values == nullptr) return;
  cv::Mat lut_in(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) lut_in.at<unsigned char>(i) = static_cast<unsigned char>(i);
  cv::Mat lut;
  cv::applyColorMap(lut_in, lut, style.colormap);
  const double scale = 255.0 / (style.max_value - style.min_value);
  for (int v = 0; v < image_.rows; ++v) {
    cv::Vec3b* row_px = image_.ptr<cv::Vec3b>(v);
    for (int u = 0; u < image_.cols; ++u) {
      const Vec2 local = ToLocal(placement.frame, ToWorld({u + 0.5, v + 0.5}));
      const long c = std::lround((local.x() - placement.origin_x) / placement.col_step);
      const long r = std::lround((local.y() - placement.origin_y) / placement.row_step);
      if (c < 0 || c >= cols || r < 0 || r >= rows) continue;
      const float value = values[r * cols + c];
      if (!(value > style.transparent_below)) continue;
      const int index = static_cast<int>(std::clamp((value - style.min_value) * scale, 0.0, 255.0));
      const cv::Vec3b heat = lut.at<cv::Vec3b>(index);
      for (int ch = 0; ch < 3; ++ch) {
        row_px[u][ch] = cv::saturate_cast<unsigned char>(style.alpha * heat[ch] +
                                                         (1.0 - style.alpha) * row_px[u][ch]);
      }
    }
  }
}

void BevCanvas::DrawColorBar(const HeatmapStyle& style, const std::string& label) {
  const int height = std::max(20, image_.rows / 3);
  const int width = 14;
  const int x0 = image_.cols - width - 60;
  const int y0 = 40;
  if (x0 < 0) return;
  cv::Mat ramp(height, 1, CV_8UC1);
  for (int i = 0; i < height; ++i) {
    ramp.at<unsigned char>(i) = static_cast<unsigned char>(255 - i * 255 / (height - 1));
  }
  cv::Mat colored;
  cv::applyColorMap(ramp, colored, style.colormap);
  cv::Mat strip;
  cv::resize(colored, strip, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
  strip.copyTo(image_(cv::Rect(x0, y0, width, height)));
  const Color ink{30, 30, 30};
  cv::rectangle(image_, cv::Rect(x0, y0, width, height), Bgr(ink), 1);
  DrawTextAtPixel({x0 + width + 4.0, y0 + 10.0}, FormatValue(style.max_value), ink, 0.4);
  DrawTextAtPixel({x0 + width + 4.0, y0 + height + 0.0}, FormatValue(style.min_value), ink, 0.4);
  DrawTextAtPixel({x0 - 10.0, y0 - 8.0}, label, ink, 0.45);
}

void BevCanvas::WritePng(const std::string& path) const {
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  bool ok = false;
  try {
    ok = cv::imwrite(path, image_);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace g2dp
