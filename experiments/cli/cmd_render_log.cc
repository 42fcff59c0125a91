// `g2dp render log --log FILE --scenario FILE --out PNG [--steps 0,50,100] [--width 80]`: draws
// a SimulationLog as a strip of bird's-eye panels centred on the ego, one per chosen step: map,
// objects, the ego's trail and box, and the trajectory the planner returned at that step.
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "evaluation/simulation_log.h"
#include "experiments/cli/commands.h"
#include "experiments/viz/bev_canvas.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

struct RenderLogArgs {
  std::string log;
  std::string scenario;
  std::string out;
  std::string steps;  // empty: 4 evenly spaced
  double width_m = 80.0;
  double height_m = 60.0;
  double meters_per_pixel = 0.1;
  std::string gif;
  int gif_stride = 2;
};

// A minimal GIF89a writer: a fixed 6 x 7 x 6 colour cube as the global palette, LZW-coded
// frames (variable code size 9..12 bits with a clear code when the table is full), looping.
class GifWriter {
 public:
  GifWriter(const std::string& path, int width, int height, int delay_cs)
      : out_(path, std::ios::binary), width_(width), height_(height), delay_(delay_cs) {
    if (!out_) throw std::runtime_error("cannot write " + path);
    out_.write("GIF89a", 6);
    Word(width);
    Word(height);
    out_.put(static_cast<char>(0xF7));  // global table, 8-bit colour, 256 entries
    out_.put(0);
    out_.put(0);
    for (int i = 0; i < 256; ++i) {
      const int r = i / 42, g = (i / 6) % 7, b = i % 6;
      out_.put(static_cast<char>(i < 252 ? r * 51 : 0));
      out_.put(static_cast<char>(i < 252 ? g * 255 / 6 : 0));
      out_.put(static_cast<char>(i < 252 ? b * 51 : 0));
    }
    const unsigned char loop[] = {0x21, 0xFF, 0x0B, 'N', 'E',  'T',  'S',  'C',  'A', 'P',
                                  'E',  '2',  '.',  '0', 0x03, 0x01, 0x00, 0x00, 0x00};
    out_.write(reinterpret_cast<const char*>(loop), sizeof(loop));
  }
  ~GifWriter() { out_.put(0x3B); }

  // `bgr` must be width x height, 8-bit BGR.
  void AddFrame(const cv::Mat& bgr) {
    const unsigned char gce[] = {0x21,
                                 0xF9,
                                 0x04,
                                 0x04,
                                 static_cast<unsigned char>(delay_ & 0xFF),
                                 static_cast<unsigned char>(delay_ >> 8),
                                 0x00,
                                 0x00};
    out_.write(reinterpret_cast<const char*>(gce), sizeof(gce));
    out_.put(0x2C);
    Word(0);
    Word(0);
    Word(width_);
    Word(height_);
    out_.put(0);
    out_.put(8);  // LZW minimum code size
    std::vector<std::uint8_t> pixels;
    pixels.reserve(static_cast<size_t>(width_) * height_);
    for (int y = 0; y < height_; ++y) {
      const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
      for (int x = 0; x < width_; ++x) {
        const int b = (row[x][0] * 5 + 127) / 255, g = (row[x][1] * 6 + 127) / 255,
                  r = (row[x][2] * 5 + 127) / 255;
        pixels.push_back(static_cast<std::uint8_t>(r * 42 + g * 6 + b));
      }
    }
    Lzw(pixels);
  }

 private:
  void Word(int v) {
    out_.put(static_cast<char>(v & 0xFF));
    out_.put(static_cast<char>((v >> 8) & 0xFF));
  }
  void Code(int code, int size) {
    bits_ |= static_cast<std::uint32_t>(code) << bit_count_;
    bit_count_ += size;
    while (bit_count_ >= 8) {
      block_.push_back(static_cast<char>(bits_ & 0xFF));
      bits_ >>= 8;
      bit_count_ -= 8;
      if (block_.size() == 255) FlushBlock();
    }
  }
  void FlushBlock() {
    if (block_.empty()) return;
    out_.put(static_cast<char>(block_.size()));
    out_.write(block_.data(), block_.size());
    block_.clear();
  }
  void Lzw(const std::vector<std::uint8_t>& pixels) {
    constexpr int kClear = 256;
    std::vector<std::uint16_t> next(4096 * 256, 0);  // (prefix code, byte) -> code
    int size = 9, max_code = kClear + 1;
    Code(kClear, size);
    int current = pixels.empty() ? 0 : pixels[0];
    for (size_t i = 1; i < pixels.size(); ++i) {
      const int value = pixels[i];
      std::uint16_t& entry = next[current * 256 + value];
      if (entry) {
        current = entry;
        continue;
      }
      Code(current, size);
      entry = static_cast<std::uint16_t>(++max_code);
      if (max_code >= (1 << size)) ++size;
      if (max_code == 4095) {
        Code(kClear, size);
        std::fill(next.begin(), next.end(), 0);
        size = 9;
        max_code = kClear + 1;
      }
      current = value;
    }
    Code(current, size);
    Code(kClear, size);
    Code(kClear + 1, 9);
    if (bit_count_ > 0) {
      block_.push_back(static_cast<char>(bits_ & 0xFF));
      bits_ = 0;
      bit_count_ = 0;
    }
    FlushBlock();
    out_.put(0);
  }

  std::ofstream out_;
  int width_, height_, delay_;
  std::uint32_t bits_ = 0;
  int bit_count_ = 0;
  std::vector<char> block_;
};

Color ColorOf(AgentType type) {
  switch (type) {
    case AgentType::kVehicle:
      return {60, 110, 200};
    case AgentType::kPedestrian:
      return {240, 150, 30};
    case AgentType::kBicycle:
      return {150, 60, 190};
    default:
      return {120, 120, 120};
  }
}

std::vector<int> ParseSteps(const std::string& text, int count) {
  std::vector<int> steps;
  if (text.empty()) {
    for (int k = 0; k < 4; ++k) steps.push_back(std::max(0, (count - 1) * k / 3));
    return steps;
  }
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const int step = std::stoi(item);
    if (step < 0 || step >= count) {
      throw std::invalid_argument("--steps: step " + item + " outside the log's 0.." +
                                  std::to_string(count - 1));
    }
    steps.push_back(step);
  }
  return steps;
}

cv::Mat Panel(const Scenario& scenario, const SimulationLog& log, int step,
              const RenderLogArgs& args) {
  const SimulationStep& s = log.steps[step];
  BevCanvas::Options options;
  options.center = scenario.ego_vehicle.BoxAt(s.ego.pose).center;
  options.width_m = args.width_m;
  options.height_m = args.height_m;
  options.meters_per_pixel = args.meters_per_pixel;
  BevCanvas canvas(options);
  for (const Polygon& p : scenario.map.drivable_area) canvas.FillPolygon(p, {225, 225, 225});
  for (const Lane& lane : scenario.map.lanes) {
    canvas.FillPolygon(lane.AsPolygon(), {205, 205, 210}, 0.6);
    canvas.DrawPolyline(lane.centerline.points(), {255, 255, 255}, 1, 1.0);
  }
  for (const TrackedObject& o : s.objects) {
    canvas.DrawBox(o.box, ColorOf(o.type), {20, 20, 20}, 0.9);
  }
  std::vector<Vec2> trail;
  for (int k = 0; k <= step; ++k) trail.push_back(log.steps[k].ego.pose.position());
  canvas.DrawPolyline(trail, {200, 60, 60}, 2);
  std::vector<Vec2> plan;
  for (const Pose2& p : s.plan.poses) plan.push_back(p.position());
  canvas.DrawPolyline(plan, {30, 160, 60}, 2);
  canvas.DrawBox(scenario.ego_vehicle.BoxAt(s.ego.pose), {220, 50, 50}, {0, 0, 0}, 1.0, 2);
  std::ostringstream label;
  label << log.planner << " " << SimulationModeToString(log.mode) << "  step " << step
        << "  t=" << std::fixed << std::setprecision(1) << s.ego.time << " s  v=" << s.ego.vx
        << " m/s";
  canvas.DrawTextAtPixel({8, 20}, label.str(), {20, 20, 20}, 0.5, true);
  canvas.DrawScaleBar();
  return canvas.image().clone();
}

void RunRenderLog(const RenderLogArgs& args) {
  const SimulationLog log = ReadSimulationLog(args.log);
  const Scenario scenario = ReadScenario(args.scenario);
  if (log.steps.empty()) throw std::runtime_error(args.log + ": the log has no steps");
  if (log.scenario_id != scenario.id) {
    throw std::invalid_argument(args.log + " is of scenario '" + log.scenario_id + "', not '" +
                                scenario.id + "'");
  }
  std::vector<cv::Mat> panels;
  for (int step : ParseSteps(args.steps, static_cast<int>(log.steps.size()))) {
    panels.push_back(Panel(scenario, log, step, args));
  }
  cv::Mat strip;
  cv::hconcat(panels, strip);
  if (!cv::imwrite(args.out, strip)) throw std::runtime_error("cannot write " + args.out);
  std::cout << "wrote " << args.out << " (" << panels.size() << " panels)\n";
  if (args.gif.empty()) return;
  if (args.gif_stride < 1) throw std::invalid_argument("--gif-stride must be >= 1");
  const cv::Mat first = Panel(scenario, log, 0, args);
  GifWriter gif(args.gif, first.cols, first.rows,
                static_cast<int>(std::lround(100.0 * 0.1 * args.gif_stride)));
  int frames = 0;
  for (size_t step = 0; step < log.steps.size(); step += args.gif_stride, ++frames) {
    gif.AddFrame(step == 0 ? first : Panel(scenario, log, static_cast<int>(step), args));
  }
  std::cout << "wrote " << args.gif << " (" << frames << " frames)\n";
}

}  // namespace

void AddRenderLogCommand(CLI::App& app) {
  auto args = std::make_shared<RenderLogArgs>();
  CLI::App* group = GroupCommand(app, "render", "Draw simulation logs and other results");
  CLI::App* cmd = group->add_subcommand("log", "A SimulationLog as a PNG strip of BEV panels");
  cmd->add_option("--log", args->log, "simulation log (.json or .json.gz)")->required();
  cmd->add_option("--scenario", args->scenario, "the scenario file it was run on")->required();
  cmd->add_option("--out", args->out, "output PNG")->required();
  cmd->add_option("--steps", args->steps, "comma-separated steps (default: 4 evenly spaced)");
  cmd->add_option("--width", args->width_m, "panel width (m)")->capture_default_str();
  cmd->add_option("--height", args->height_m, "panel height (m)")->capture_default_str();
  cmd->add_option("--resolution", args->meters_per_pixel, "m per pixel")->capture_default_str();
  cmd->add_option("--gif", args->gif, "also write an animated GIF of every stride-th step");
  cmd->add_option("--gif-stride", args->gif_stride, "steps between GIF frames")
      ->capture_default_str();
  cmd->callback([args] { RunRenderLog(*args); });
}

}  // namespace g2dp
