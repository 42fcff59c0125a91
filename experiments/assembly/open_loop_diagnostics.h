// Open-loop diagnostics of guidance, per planning call: what guidance does to a plan, independent
// of the tracker and the simulator (issue "grid guidance that measurably helps"). A guided planner
// with `diagnostics: {enabled: true}` samples every call twice with the call's noise seed, hook off
// (the plan before guidance) and hook on (the plan it returns), and records
//
//   energy_before, energy_after   E of the strategy's energy at either plan (guided planners only)
//   step_shift_mean_m             mean over guided solver steps and poses of |dp|, the position
//                                 change that one guided correction makes to x0_hat (sample 0, m)
//   step_shift_max_m              the largest such |dp| of the call
//   zero_gradient                 1 when every guided step changed x0_hat by exactly 0, else 0
//   nonfinite_gradient            1 when the hook reported a non-finite energy or gradient
//   oracle_overlap_<t>s_{before,after}     footprint overlap with the logged occupancy at t s
//   predicted_overlap_<t>s_{before,after}  the same with the diagnostic predictor's occupancy
//
// Footprint overlap at pose k: the mean of O_k over sample points of the ego box at pose k, on a
// lattice of the grid's resolution (centres of resolution-sized sub-cells of the box), each
// reading the cell that contains it; points outside the grid read 0. O is in [0, 1], so the
// overlap is the covered share of the footprint (oracle) or its expected value (predicted). The
// oracle predictor rasterises the logged futures; the predicted one is `predictor` (default the
// shipped U-Net), the same for every variant so that their numbers compare.
//
// A scenario's diagnostics are the means over the calls that recorded them (maxima for *_max_m),
// with `calls` the number of calls; planners that hold them expose them through DiagnosticsSource.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/planner.h"
#include "core/trajectory.h"
#include "occupancy/occupancy_predictor.h"

namespace g2dp {

struct SamplerTrace;
class EnergyTerm;

struct OpenLoopDiagnosticsOptions {
  bool enabled = false;
  std::string predictor = "unet";  // occupancy predictor of the predicted overlaps (none: skip)
  YAML::Node predictor_options;    // its options (default: the predictor's defaults)
  std::vector<double> overlap_times = {1.0, 2.0, 3.0};  // s after the call

  template <typename V>
  void Visit(V& v) {
    v("enabled", enabled, "record open-loop diagnostics per call (samples each call twice)");
    v("predictor", predictor, "occupancy predictor of the predicted overlaps, or none");
    v("predictor_options", predictor_options, "that predictor's options");
    v("overlap_times", overlap_times, "s after the call at which footprint overlaps are taken");
  }
  bool IsValid(std::string* error) const;
};

// Implemented by planners that record per-scenario diagnostics (reset by Planner::Reset).
class DiagnosticsSource {
 public:
  virtual ~DiagnosticsSource() = default;
  // name -> value over the calls since the last Reset; empty when nothing was recorded.
  virtual std::map<std::string, double> ScenarioDiagnostics() const = 0;
};

// Mean of O at `slice` (cells() floats on `grid`) over the ego box at `pose` (ego frame), sampled
// as described above.
double FootprintOverlap(const GridSpec& grid, const float* slice, const VehicleParameters& vehicle,
                        const Pose2& pose);

// Largest and mean position change |dp| (m) of one guided correction over the poses of sample 0,
// for every guided entry of `trace`: {mean over entries of the per-entry mean, max over all}.
// Entries whose correction is exactly zero count with 0. `guided_entries` and `zero_entries`
// receive the counts.
void TraceShifts(const SamplerTrace& trace, double* mean_m, double* max_m, int* guided_entries,
                 int* zero_entries);

// Computes the diagnostics of calls and accumulates them over a scenario.
class OpenLoopDiagnostics {
 public:
  // `config` names the fields in errors (the planner file's `diagnostics` node).
  OpenLoopDiagnostics(const OpenLoopDiagnosticsOptions& options, const ConfigNode& config);

  void Reset() { sums_.clear(), calls_ = 0; }
  // One call: the plans before and after guidance (global frame, equal when unguided), the
  // strategy's energy (null when none), the guided sampling's trace and its failure count.
  void Record(const PlannerInput& input, const Trajectory& before, const Trajectory& after,
              const EnergyTerm* energy, const SamplerTrace& trace, int guidance_failures);
  std::map<std::string, double> Scenario() const;

 private:
  void RecordOverlaps(const std::string& prefix, OccupancyPredictor& predictor,
                      const PlannerInput& input, const Trajectory& before, const Trajectory& after);
  void Add(const std::string& name, double value, bool is_max = false);

  OpenLoopDiagnosticsOptions options_;
  std::unique_ptr<OccupancyPredictor> oracle_, predicted_;
  std::vector<float> occupancy_;
  struct Accumulator {
    double value = 0.0;  // sum, or max when is_max
    int count = 0;
    bool is_max = false;
  };
  std::map<std::string, Accumulator> sums_;
  int calls_ = 0;
};

}  // namespace g2dp
