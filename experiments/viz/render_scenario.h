// Bird's-eye renders of a scenario at one frame: drivable area, walkways, lanes and their
// boundaries, crosswalks, intersections, traffic-light states at the stop lines, the route, the
// expert log, the goal, agents as boxes with heading ticks and their future paths, the ego box, a
// scale bar and a title. The layers are drawn onto a BevCanvas, so other figures (simulation logs,
// cost volumes) can draw the scene first and then their own layers.
//
//   RenderScenarioOptions options;
//   options.frame = 40;
//   WriteScenarioPng(scenario, "out/scene.png", options);
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/scenario.h"
#include "experiments/viz/bev_canvas.h"

namespace g2dp {

struct RenderScenarioOptions {
  int frame = -1;                  // scenario frame to draw; -1 = the start frame
  double meters_per_pixel = 0.15;  // finest resolution; coarser when the view is large
  double view_size_m = 0.0;        // square view side; 0 fits ego, expert log, goal and agents
  double min_view_m = 60.0;        // bounds on the fitted view side
  double max_view_m = 300.0;
  int max_image_px = 1400;  // the image side never exceeds this
  double future_s = 8.0;    // length of the agents' future paths drawn
  bool show_agent_ids = false;
  bool show_expert_log = true;

  template <typename V>
  void Visit(V& v) {
    v("frame", frame, "frame to draw (-1 = start frame)");
    v("meters_per_pixel", meters_per_pixel, "finest resolution (m per pixel)");
    v("view_size_m", view_size_m, "square view side in m (0 = fit the scene)");
    v("min_view_m", min_view_m, "smallest fitted view side (m)");
    v("max_view_m", max_view_m, "largest fitted view side (m)");
    v("max_image_px", max_image_px, "largest image side (pixels)");
    v("future_s", future_s, "seconds of agent future path drawn");
    v("show_agent_ids", show_agent_ids, "label agents with their ids");
    v("show_expert_log", show_expert_log, "draw the expert ego log");
  }
  bool IsValid(std::string* error) const;
};

// The frame drawn for `options.frame` (clamped to the scenario; -1 = start frame).
int RenderFrame(const Scenario& scenario, const RenderScenarioOptions& options);

// The view: centred on the bounding box of the ego at the frame, the expert log, the goal and
// the agents within 50 m of the ego (padded by 15 m), its side clamped to [min_view_m,
// max_view_m] (or view_size_m), resolution max(meters_per_pixel, side / max_image_px).
BevCanvas::Options FitScenarioView(const Scenario& scenario, const RenderScenarioOptions& options);

// Draws the map layers only (drivable area, walkways, lanes, crosswalks, route, lights at
// `frame`).
void DrawScenarioMap(BevCanvas& canvas, const Scenario& scenario, int frame);
// Draws everything: map, expert log, goal, agents with futures, ego, scale bar, title.
void DrawScenario(BevCanvas& canvas, const Scenario& scenario,
                  const RenderScenarioOptions& options);

// The render as an 8-bit BGR image. Throws std::invalid_argument on invalid options.
cv::Mat RenderScenario(const Scenario& scenario, const RenderScenarioOptions& options = {});
// Writes the render as PNG (folders created); throws std::runtime_error naming the path.
void WriteScenarioPng(const Scenario& scenario, const std::string& path,
                      const RenderScenarioOptions& options = {});

}  // namespace g2dp
