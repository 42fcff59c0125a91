// `oracle`: the true future footprints from the log (PlannerInput::scenario), rasterised; also the
// training label of the learned predictor. O_tau = 1 on cells whose centre lies in the box of an
// agent valid at scenario frame input.frame + round(tau * slice_dt / scenario.dt), 0 elsewhere
// (slices past the log's end stay 0). Requires input.scenario (std::invalid_argument otherwise).
#pragma once

#include "occupancy/occupancy_predictor.h"

namespace g2dp {

struct OraclePredictorOptions {
  OccupancyGridOptions grid;
  bool include_static = true;  // also rasterise static objects

  template <typename V>
  void Visit(V& v) {
    v("grid", grid, "grid and time axis");
    v("include_static", include_static, "rasterise static objects too");
  }
  bool IsValid(std::string* error) const;
};

class OraclePredictor : public OccupancyPredictor {
 public:
  explicit OraclePredictor(OraclePredictorOptions options);
  std::string_view name() const override { return "oracle"; }
  const OccupancyGridOptions& grid_options() const override { return options_.grid; }
  void Predict(const PlannerInput& input, std::vector<float>* occupancy) override;

 private:
  OraclePredictorOptions options_;
};

// Rasterises the footprints of `scenario`'s agents at `frame` (ego frame `ego`) into `slice`
// (cells() floats, set to 1 on cells whose centre is inside a box; not cleared first). Shared by
// the oracle and the training labels.
void RasterizeAgentsAtFrame(const Scenario& scenario, int frame, const Pose2& ego,
                            const GridSpec& grid, bool include_static, float* slice);

}  // namespace g2dp
