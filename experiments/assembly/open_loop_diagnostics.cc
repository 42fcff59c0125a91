// Open-loop diagnostics of guidance (see open_loop_diagnostics.h).
#include "experiments/assembly/open_loop_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/energy.h"
#include "diffusion/dpm_solver.h"
#include "experiments/assembly/planning_context.h"
#include "guidance/sampler_hook.h"
#include "occupancy/oracle_predictor.h"

namespace g2dp {
namespace {

// "1s", "2.5s": the name of an overlap time.
std::string TimeName(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%gs", t);
  return buffer;
}

}  // namespace

bool OpenLoopDiagnosticsOptions::IsValid(std::string* error) const {
  for (double t : overlap_times) {
    if (!(t > 0.0)) {
      if (error) *error = "overlap_times must be > 0 s, got " + std::to_string(t);
      return false;
    }
  }
  return true;
}

double FootprintOverlap(const GridSpec& grid, const float* slice, const VehicleParameters& vehicle,
                        const Pose2& pose) {
  const double res = grid.resolution;
  const double length = vehicle.front_length + vehicle.rear_length;
  const int nu = std::max(1, static_cast<int>(std::ceil(length / res)));
  const int nv = std::max(1, static_cast<int>(std::ceil(vehicle.width / res)));
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  double sum = 0.0;
  for (int a = 0; a < nu; ++a) {
    const double u = -vehicle.rear_length + (a + 0.5) * length / nu;
    for (int b = 0; b < nv; ++b) {
      const double v = -0.5 * vehicle.width + (b + 0.5) * vehicle.width / nv;
      const double x = pose.x + c * u - s * v, y = pose.y + s * u + c * v;
      const int i = static_cast<int>(std::floor((x - grid.origin_x) / res));
      const int j = static_cast<int>(std::floor((y - grid.origin_y) / res));
      if (i < 0 || j < 0 || i >= grid.size_x || j >= grid.size_y) continue;
      sum += slice[static_cast<size_t>(j) * grid.size_x + i];
    }
  }
  return sum / (nu * nv);
}

void TraceShifts(const SamplerTrace& trace, double* mean_m, double* max_m, int* guided_entries,
                 int* zero_entries) {
  double mean_sum = 0.0, max_shift = 0.0;
  int guided = 0, zero = 0;
  for (const SamplerTrace::Entry& entry : trace.entries) {
    if (!entry.guided) continue;
    const int poses = entry.step.num_poses;
    double sum = 0.0, largest = 0.0;
    for (int p = 1; p < poses; ++p) {  // sample 0; pose 0 is the current state
      const double dx =
          (entry.x0_corrected[p * 4] - entry.x0_raw[p * 4]) * NormalisedState::kStd[0];
      const double dy =
          (entry.x0_corrected[p * 4 + 1] - entry.x0_raw[p * 4 + 1]) * NormalisedState::kStd[1];
      const double shift = std::hypot(dx, dy);
      sum += shift;
      largest = std::max(largest, shift);
    }
    ++guided;
    zero += largest == 0.0 ? 1 : 0;
    mean_sum += poses > 1 ? sum / (poses - 1) : 0.0;
    max_shift = std::max(max_shift, largest);
  }
  *mean_m = guided > 0 ? mean_sum / guided : 0.0;
  *max_m = max_shift;
  *guided_entries = guided;
  *zero_entries = zero;
}

OpenLoopDiagnostics::OpenLoopDiagnostics(const OpenLoopDiagnosticsOptions& options,
                                         const ConfigNode& config)
    : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw ConfigError(config.Where("overlap_times") + ": " + error);
  oracle_ = std::make_unique<OraclePredictor>(OraclePredictorOptions{});
  if (options_.predictor != "none") {
    const ConfigNode predictor_options(
        options_.predictor_options ? options_.predictor_options : YAML::Node(YAML::NodeType::Map),
        config.source(), config.PathOf("predictor_options"));
    predicted_ = MakeOccupancyPredictor(options_.predictor, predictor_options);
  }
}

void OpenLoopDiagnostics::Add(const std::string& name, double value, bool is_max) {
  Accumulator& a = sums_[name];
  a.value = a.count == 0 ? value : (is_max ? std::max(a.value, value) : a.value + value);
  a.is_max = is_max;
  ++a.count;
}

void OpenLoopDiagnostics::RecordOverlaps(const std::string& prefix, OccupancyPredictor& predictor,
                                         const PlannerInput& input, const Trajectory& local_before,
                                         const Trajectory& local_after) {
  predictor.Predict(input, &occupancy_);
  const GridSpec& grid = predictor.grid();
  const VehicleParameters vehicle = input.vehicle ? *input.vehicle : VehicleParameters{};
  for (double t : options_.overlap_times) {
    const int tau = static_cast<int>(std::lround(t / predictor.slice_dt()));
    const int k = static_cast<int>(std::lround(t / local_after.dt));
    if (tau < 1 || tau > predictor.num_slices() || k >= local_after.size() ||
        k >= local_before.size()) {
      continue;
    }
    const float* slice = occupancy_.data() + static_cast<size_t>(tau - 1) * grid.cells();
    const std::string name = prefix + "_overlap_" + TimeName(t);
    Add(name + "_before", FootprintOverlap(grid, slice, vehicle, local_before.poses[k]));
    Add(name + "_after", FootprintOverlap(grid, slice, vehicle, local_after.poses[k]));
  }
}

void OpenLoopDiagnostics::Record(const PlannerInput& input, const Trajectory& before,
                                 const Trajectory& after, const EnergyTerm* energy,
                                 const SamplerTrace& trace, int guidance_failures) {
  ++calls_;
  const Trajectory local_before = before.InFrame(input.ego.pose);  // the energy's, the grids' frame
  const Trajectory local_after = after.InFrame(input.ego.pose);
  if (energy != nullptr) {
    double e_before = 0.0, e_after = 0.0;
    if (energy->Evaluate(local_before, &e_before, nullptr)) Add("energy_before", e_before);
    if (energy->Evaluate(local_after, &e_after, nullptr)) {
      Add("energy_after", e_after);
    }
  }
  double mean_m = 0.0, max_m = 0.0;
  int guided = 0, zero = 0;
  TraceShifts(trace, &mean_m, &max_m, &guided, &zero);
  if (guided > 0) {
    Add("step_shift_mean_m", mean_m);
    Add("step_shift_max_m", max_m, true);
    Add("zero_gradient", zero == guided ? 1.0 : 0.0);
    Add("nonfinite_gradient", guidance_failures > 0 ? 1.0 : 0.0);
  }
  if (input.scenario != nullptr) {
    RecordOverlaps("oracle", *oracle_, input, local_before, local_after);
  }
  if (predicted_) RecordOverlaps("predicted", *predicted_, input, local_before, local_after);
}

std::map<std::string, double> OpenLoopDiagnostics::Scenario() const {
  std::map<std::string, double> out;
  if (calls_ == 0) return out;
  out["calls"] = calls_;
  for (const auto& [name, a] : sums_) out[name] = a.is_max ? a.value : a.value / a.count;
  return out;
}

}  // namespace g2dp
