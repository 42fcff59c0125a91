// The `pdm` refiner: PDM-Closed / STR-style proposal scoring (reference_planners.md 4).
//
// Proposals: the route centreline with `centerline_offsets` and the sampled path (and each extra
// candidate's path when given) with `sample_offsets`, each x IDM at `speed_fractions` of the speed
// limit (pdm_proposals.h); plus the sample itself (and the other candidates) as raw trajectories.
// Each is tracked by the evaluation layer's LQR + kinematic bicycle (TwoStageController) from the
// current ego state, against agents predicted at constant velocity, and scored with the
// evaluation layer's metric functions over `horizon_steps`:
//   score = (collisions x drivable x direction) x (w_p progress + w_t TTC + w_c comfort) / sum(w),
// with progress = raw progress along the centreline x multipliers, divided by the best (1 when
// the best is below `min_progress`: nuPlan's progress threshold of 2 m, where PDM-Closed uses
// 0.1 m). Comfort is nuPlan's ego_is_comfortable over the rollout, as in PDM-Closed, or with
// `comfort_history_steps` H > 0 over the last H driven states before the current one followed by
// the rollout: then a proposal whose acceleration jumps from the driven one fails the jerk
// bounds, as it would in the driven trajectory that the closed-loop metric reads. The first argmax
// wins (proposals are ordered raw sample, then paths by |offset|). With `evasive_offsets` (default)
// a proposal on a laterally offset path competes only when no unshifted proposal is safe
// (multipliers 1 and TTC 1), or when it gains more than `offset_min_gain` metres of progress over
// the best safe unshifted one (passing an obstacle that blocks the lane): offsets are for avoiding,
// not for the progress an inner offset gains on a curve or by slipping past a leader at a crawl
// (which made IDM + pdm cut right turns off the road and swerve at intersections); false gives
// PDM-Closed's plain argmax. If the winner is a raw trajectory it is output unchanged, otherwise
// the proposal itself is (IDM along its path, as PDM-Closed outputs it; the simulated rollout would
// add the tracker's lag a second time when the simulator tracks it). Emergency brake as PDM-Closed:
// when the winner's first at-fault collision is within `brake_time` s and the ego speed is at most
// `brake_max_speed`, a braking trajectory along the winner's path is returned instead.
//
// Summary: objective_before = the sample's score, objective_after = the winner's (higher is
// better); winner / winner_name name the proposal; returned_input when the sample won.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "evaluation/controller.h"
#include "evaluation/idm_agents.h"
#include "evaluation/metrics.h"
#include "refine/pdm_proposals.h"
#include "refine/refiner.h"

namespace g2dp {

struct PdmRefinerOptions {
  std::vector<double> centerline_offsets = {0.0};
  std::vector<double> sample_offsets = {-1.0, 0.0, 1.0};
  std::vector<double> speed_fractions = {0.2, 0.4, 0.6, 0.8, 1.0};
  bool include_sample = true;      // the raw sample is a proposal
  bool include_candidates = true;  // the other candidates (raw and as paths) are proposals
  int horizon_steps = 30;          // scored steps at dt
  double dt = 0.1;
  double fallback_speed_limit = 15.0;  // m/s when the ego lane has none
  double agent_range = 60.0;           // m
  double centerline_behind = 10.0;     // m
  double centerline_ahead = 120.0;     // m
  double progress_weight = 5.0;
  double ttc_weight = 5.0;
  double comfort_weight = 2.0;
  int comfort_history_steps = 0;  // driven states before the current one that comfort reads
  double min_progress = 2.0;      // m: below this best progress every proposal's progress is 1
  bool evasive_offsets = true;    // offset paths must buy safety or offset_min_gain of progress
  double offset_min_gain = 1.5;   // m of progress over the best safe unshifted proposal
  bool emergency_brake = true;
  double brake_time = 2.0;       // s
  double brake_max_speed = 5.0;  // m/s
  double brake_decel = 4.05;     // m/s^2
  IdmOptions idm = PdmIdm();
  ControllerOptions controller;
  MetricOptions metrics;

  // PDM-Closed's IDM: s0 1 m, T 1.5 s, a 1.5, b 3.0, exponent 10.
  static IdmOptions PdmIdm();

  template <typename V>
  void Visit(V& v) {
    v("centerline_offsets", centerline_offsets, "lateral offsets of centreline paths (m)");
    v("sample_offsets", sample_offsets, "lateral offsets of sampled-path paths (m)");
    v("speed_fractions", speed_fractions, "IDM target speed as fractions of the limit");
    v("include_sample", include_sample, "the raw sample competes as a proposal");
    v("include_candidates", include_candidates, "other candidates compete (raw and as paths)");
    v("horizon_steps", horizon_steps, "scored simulation steps");
    v("dt", dt, "simulation step (s)");
    v("fallback_speed_limit", fallback_speed_limit, "m/s without a lane speed limit");
    v("agent_range", agent_range, "m: agents farther from the ego are ignored");
    v("centerline_behind", centerline_behind, "m of centreline kept behind the ego");
    v("centerline_ahead", centerline_ahead, "m of centreline kept ahead of the ego");
    v("progress_weight", progress_weight, "weight of progress in the score");
    v("ttc_weight", ttc_weight, "weight of TTC in the score");
    v("comfort_weight", comfort_weight, "weight of comfort in the score");
    v("comfort_history_steps", comfort_history_steps,
      "driven states before the current one that comfort reads with the rollout (0: PDM-Closed)");
    v("min_progress", min_progress, "m: progress counts only when the best passes it");
    v("evasive_offsets", evasive_offsets, "offset paths compete only for safety or a large gain");
    v("offset_min_gain", offset_min_gain, "m of progress an offset must gain over the unshifted");
    v("emergency_brake", emergency_brake, "PDM-Closed's emergency brake");
    v("brake_time", brake_time, "brake when the winner collides within this (s)");
    v("brake_max_speed", brake_max_speed, "... and the ego is at most this fast (m/s)");
    v("brake_decel", brake_decel, "deceleration of the brake trajectory (m/s^2)");
    v("idm", idm, "IDM of the proposals");
    v("controller", controller, "LQR tracker + bicycle used to simulate proposals");
    v("metrics", metrics, "metric thresholds");
  }
  bool IsValid(std::string* error) const;
};

// One scored proposal (exposed for tests and analysis).
struct PdmProposalScore {
  std::string name;
  double score = 0.0;
  double multiplier = 1.0;
  double progress = 0.0;  // raw progress along the centreline (m)
  double ttc = 1.0;
  double comfort = 1.0;
  double first_at_fault_time = 1e9;  // s
};

class PdmRefiner : public Refiner {
 public:
  explicit PdmRefiner(const PdmRefinerOptions& options);
  ~PdmRefiner() override;
  std::string_view name() const override { return "pdm"; }
  RefineResult Refine(const RefineRequest& request) override;
  // Scores of the last Refine call, in proposal order.
  const std::vector<PdmProposalScore>& last_scores() const { return scores_; }

 private:
  struct Proposal;
  void BuildProposals(const RefineRequest& request, int steps, std::vector<Proposal>* out);
  void ScoreProposals(const RefineRequest& request, std::vector<Proposal>* proposals);
  int SelectWinner(const std::vector<Proposal>& proposals) const;
  const MapIndex* IndexFor(const Map* map);

  PdmRefinerOptions options_;
  std::vector<PdmProposalScore> scores_;
  const Map* indexed_map_ = nullptr;
  std::unique_ptr<MapIndex> map_index_;
  std::unique_ptr<Map> empty_map_;
  // Per-call state shared by BuildProposals and ScoreProposals.
  std::vector<ProposalPath> paths_;
  std::vector<std::vector<TrackedObject>> objects_;
  Polyline centerline_;  // progress is measured along it (the sample path without a route)
};

}  // namespace g2dp
