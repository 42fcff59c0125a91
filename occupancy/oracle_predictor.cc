#include "occupancy/oracle_predictor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "occupancy/grid_painter.h"

namespace g2dp {

bool OccupancyGridOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  std::string grid_error;
  if (!grid.IsValid(&grid_error)) {
    why << "grid: " << grid_error;
  } else if (num_slices < 1) {
    why << "num_slices must be >= 1, got " << num_slices;
  } else if (!(slice_dt > 0.0)) {
    why << "slice_dt must be > 0, got " << slice_dt;
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

bool OraclePredictorOptions::IsValid(std::string* error) const { return grid.IsValid(error); }

OraclePredictor::OraclePredictor(OraclePredictorOptions options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("oracle predictor: " + error);
}

void RasterizeAgentsAtFrame(const Scenario& scenario, int frame, const Pose2& ego,
                            const GridSpec& grid, bool include_static, float* slice) {
  if (frame < 0 || frame >= scenario.num_frames) return;
  GridPainter painter(grid, ego, 0);
  cv::Mat image = painter.Wrap(slice);
  for (const Agent& agent : scenario.agents) {
    if (!include_static && agent.type == AgentType::kStaticObject) continue;
    if (!agent.ValidAt(frame)) continue;
    const AgentState& s = agent.states[frame];
    if (!painter.MayTouch(s.position(), 0.5 * std::hypot(agent.length, agent.width))) continue;
    painter.FillBox(image, OrientedBox{s.position(), s.heading, agent.length, agent.width}, 1.0);
  }
}

void OraclePredictor::Predict(const PlannerInput& input, std::vector<float>* occupancy) {
  if (input.scenario == nullptr) {
    throw std::invalid_argument(
        "oracle occupancy predictor needs PlannerInput::scenario (the log)");
  }
  const Scenario& scenario = *input.scenario;
  const OccupancyGridOptions& g = options_.grid;
  const size_t cells = g.grid.cells();
  occupancy->assign(cells * g.num_slices, 0.0f);
  for (int tau = 1; tau <= g.num_slices; ++tau) {
    const int frame = input.frame + static_cast<int>(std::lround(tau * g.slice_dt / scenario.dt));
    RasterizeAgentsAtFrame(scenario, frame, input.ego.pose, g.grid, options_.include_static,
                           occupancy->data() + (tau - 1) * cells);
  }
}

}  // namespace g2dp
