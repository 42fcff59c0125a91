// The pdm refiner: proposals, simulation with the evaluation layer's controller, scoring with its
// metric functions, selection and the emergency brake (see pdm_refiner.h).
#include "refine/pdm_refiner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "refine/nlp_refine.h"
#include "refine/pdm_proposals.h"

namespace g2dp {
namespace {

// The last `steps` driven states before the current one (ego_history ends with it), oldest first.
std::vector<EgoState> DrivenBefore(const PlannerInput& input, int steps) {
  const std::vector<EgoState>& history = input.ego_history;
  const int before = static_cast<int>(history.size()) - 1;
  if (before <= 0 || steps <= 0) return {};
  const int n = std::min(steps, before);
  return std::vector<EgoState>(history.begin() + (before - n), history.begin() + before);
}

std::string OffsetName(const char* base, double offset) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%s%+.1fm", base, offset);
  return buffer;
}

double SpeedLimitAt(const PlannerInput& input, double fallback) {
  if (!input.map) return fallback;
  const int id = input.map->NearestLane(input.ego.pose.position(), input.ego.pose.heading);
  const Lane* lane = id >= 0 ? input.map->FindLane(id) : nullptr;
  return lane && lane->speed_limit > 0.0 ? lane->speed_limit : fallback;
}

}  // namespace

struct PdmRefiner::Proposal {
  std::string name;
  Trajectory trajectory;            // what the controller tracks (global frame)
  const Trajectory* raw = nullptr;  // the original when this is a raw sample / candidate
  const Polyline* path = nullptr;   // the path it follows (null for raw)
  bool shifted = false;             // on a laterally offset path
  std::vector<EgoState> simulated;
  PdmProposalScore score;
};

IdmOptions PdmRefinerOptions::PdmIdm() {
  IdmOptions idm;
  idm.min_gap = 1.0;
  idm.headway_time = 1.5;
  idm.accel_max = 1.5;
  idm.decel_max = 3.0;
  idm.exponent = 10.0;
  return idm;
}

bool PdmRefinerOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (horizon_steps < 1 || !(dt > 0.0)) return fail("need horizon_steps >= 1 and dt > 0");
  for (double f : speed_fractions) {
    if (!(f > 0.0)) return fail("speed_fractions must be > 0");
  }
  if (!(fallback_speed_limit > 0.0)) return fail("fallback_speed_limit must be > 0");
  if (!(progress_weight >= 0.0 && ttc_weight >= 0.0 && comfort_weight >= 0.0) ||
      progress_weight + ttc_weight + comfort_weight <= 0.0) {
    return fail("score weights must be >= 0 with a positive sum");
  }
  if (!(brake_decel > 0.0)) return fail("brake_decel must be > 0");
  if (!(min_progress >= 0.0)) return fail("min_progress must be >= 0");
  if (comfort_history_steps < 0) return fail("comfort_history_steps must be >= 0");
  if (!idm.IsValid(error) || !metrics.IsValid(error)) return false;
  return controller.tracker.IsValid(error) && controller.bicycle.IsValid(error);
}

PdmRefiner::PdmRefiner(const PdmRefinerOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("pdm refiner: " + error);
}

PdmRefiner::~PdmRefiner() = default;

const MapIndex* PdmRefiner::IndexFor(const Map* map) {
  if (!map) {
    if (!empty_map_) empty_map_ = std::make_unique<Map>();
    map = empty_map_.get();
  }
  if (map != indexed_map_ || !map_index_) {
    map_index_ = std::make_unique<MapIndex>(*map);
    indexed_map_ = map;
  }
  return map_index_.get();
}

void PdmRefiner::BuildProposals(const RefineRequest& request, int steps,
                                std::vector<Proposal>* out) {
  const PlannerInput& input = *request.input;
  const VehicleParameters vehicle = input.vehicle ? *input.vehicle : VehicleParameters{};
  const auto objects = PredictObjects(input, steps, options_.dt, options_.agent_range);
  const double limit = SpeedLimitAt(input, options_.fallback_speed_limit);
  auto add_raw = [&](const std::string& name, const Trajectory& raw) {
    Proposal p;
    p.name = name;
    p.trajectory = raw;
    p.trajectory.start_time = input.ego.time;
    p.raw = &raw;
    out->push_back(std::move(p));
  };
  if (options_.include_sample) add_raw("sample", *request.sample);
  // Paths live in paths_ so proposals can point at them. They are ordered by |offset| (sample
  // path before centreline at equal offset): the argmax keeps the first of equal scores, so an
  // offset path wins only when it scores strictly higher than the unshifted ones.
  paths_.clear();
  const Polyline centerline =
      RouteCenterline(input, options_.centerline_behind, options_.centerline_ahead);
  const double extension = limit * options_.dt * steps + 10.0;
  const Polyline sample_path = SamplePath(*request.sample, extension);
  struct Shift {
    double offset;
    bool on_sample;
  };
  std::vector<Shift> shifts;
  for (double offset : options_.sample_offsets) shifts.push_back({offset, true});
  if (!centerline.empty()) {
    for (double offset : options_.centerline_offsets) shifts.push_back({offset, false});
  }
  std::stable_sort(shifts.begin(), shifts.end(), [](const Shift& a, const Shift& b) {
    return std::abs(a.offset) < std::abs(b.offset);
  });
  for (const Shift& shift : shifts) {
    const Polyline& base = shift.on_sample ? sample_path : centerline;
    paths_.push_back(
        MakeProposalPath(OffsetName(shift.on_sample ? "sample_path" : "centerline", shift.offset),
                         OffsetPath(base, shift.offset), objects, input, vehicle));
    paths_.back().lateral_offset = shift.offset;
  }
  const bool candidates = options_.include_candidates && request.candidates;
  if (candidates) {
    for (size_t i = 0; i < request.candidates->size(); ++i) {
      const Trajectory& c = (*request.candidates)[i];
      if (c.size() < 2) continue;
      paths_.push_back(MakeProposalPath("candidate" + std::to_string(i) + "_path",
                                        SamplePath(c, extension), objects, input, vehicle));
    }
  }
  for (size_t i = 0; i < paths_.size(); ++i) {
    const ProposalPath& path = paths_[i];
    for (double fraction : options_.speed_fractions) {
      Proposal p;
      p.shifted = path.lateral_offset != 0.0;
      char suffix[32];
      std::snprintf(suffix, sizeof(suffix), "@%.1f", fraction);
      p.name = path.name + suffix;
      p.trajectory =
          IdmProposal(path, input, vehicle, options_.idm, fraction * limit, steps, options_.dt);
      p.path = &path.path;
      out->push_back(std::move(p));
    }
  }
  if (candidates) {
    for (size_t i = 0; i < request.candidates->size(); ++i) {
      const Trajectory& c = (*request.candidates)[i];
      if (c.size() >= 2) add_raw("candidate" + std::to_string(i), c);
    }
  }
  objects_ = objects;
  centerline_ = centerline.empty() ? sample_path : centerline;
}

void PdmRefiner::ScoreProposals(const RefineRequest& request, std::vector<Proposal>* proposals) {
  const PlannerInput& input = *request.input;
  const VehicleParameters vehicle = input.vehicle ? *input.vehicle : VehicleParameters{};
  const MapIndex* map = IndexFor(input.map);
  const bool has_map = input.map && (!input.map->lanes.empty() || map->has_drivable_area());
  TwoStageController controller(vehicle, options_.controller);
  const int horizon = options_.horizon_steps;
  const int steps = static_cast<int>(objects_.size()) - 1;
  MetricInput in;
  in.map = map;
  in.vehicle = vehicle;
  in.objects.assign(objects_.begin(), objects_.begin() + horizon + 1);
  const std::vector<EgoState> driven = DrivenBefore(input, options_.comfort_history_steps);
  std::vector<EgoState> comfort_states;
  for (Proposal& p : *proposals) {
    controller.Rollout(input.ego, p.trajectory, steps, options_.dt, &p.simulated);
    in.ego.assign(p.simulated.begin(), p.simulated.begin() + horizon + 1);
    const EgoGeometry geo = ComputeEgoGeometry(*map, vehicle, in.ego);
    const CollisionResult collisions = NoAtFaultCollisions(in, geo, options_.metrics);
    PdmProposalScore& s = p.score;
    s.name = p.name;
    s.multiplier = collisions.score;
    if (has_map) {
      s.multiplier *= DrivableAreaCompliance(*map, geo, options_.metrics);
      s.multiplier *= DrivingDirectionCompliance(*map, geo, in.ego, options_.metrics).score;
    }
    for (const Collision& c : collisions.collisions) {
      if (c.at_fault) s.first_at_fault_time = std::min(s.first_at_fault_time, c.step * options_.dt);
    }
    s.ttc = TimeToCollisionWithinBound(in, geo, collisions, options_.metrics).score;
    if (driven.empty()) {
      s.comfort = EgoIsComfortable(in.ego, vehicle).score;
    } else {
      comfort_states = driven;
      comfort_states.insert(comfort_states.end(), in.ego.begin(), in.ego.end());
      s.comfort = EgoIsComfortable(comfort_states, vehicle).score;
    }
    s.progress = centerline_.Project(in.ego.back().pose.position()).arc_length -
                 centerline_.Project(in.ego.front().pose.position()).arc_length;
  }
  double best_progress = 0.0;
  for (const Proposal& p : *proposals) {
    best_progress = std::max(best_progress, p.score.progress * p.score.multiplier);
  }
  const double weights = options_.progress_weight + options_.ttc_weight + options_.comfort_weight;
  for (Proposal& p : *proposals) {
    PdmProposalScore& s = p.score;
    const double progress = best_progress < options_.min_progress
                                ? 1.0
                                : std::max(0.0, s.progress * s.multiplier) / best_progress;
    s.score = s.multiplier *
              (options_.progress_weight * progress + options_.ttc_weight * s.ttc +
               options_.comfort_weight * s.comfort) /
              weights;
  }
}

int PdmRefiner::SelectWinner(const std::vector<Proposal>& proposals) const {
  // The best safe unshifted progress (safe: multipliers 1 and TTC 1; -1 when none is safe).
  double safe_progress = -1.0;
  for (const Proposal& p : proposals) {
    if (!p.shifted && p.score.multiplier == 1.0 && p.score.ttc == 1.0) {
      safe_progress = std::max(safe_progress, p.score.progress);
    }
  }
  auto eligible = [&](const Proposal& p) {
    return !options_.evasive_offsets || !p.shifted || safe_progress < 0.0 ||
           p.score.progress * p.score.multiplier > safe_progress + options_.offset_min_gain;
  };
  int best = -1;
  for (int i = 0; i < static_cast<int>(proposals.size()); ++i) {
    if (!eligible(proposals[i])) continue;
    if (best < 0 || proposals[i].score.score > proposals[best].score.score) best = i;
  }
  return std::max(best, 0);
}

RefineResult PdmRefiner::Refine(const RefineRequest& request) {
  const double start = SteadyNowMs();
  RefineResult result;
  if (!ValidateRequest(request, name(), &result)) return result;
  const PlannerInput& input = *request.input;
  const int steps = std::max(options_.horizon_steps, request.sample->size() - 1);
  std::vector<Proposal> proposals;
  BuildProposals(request, steps, &proposals);
  ScoreProposals(request, &proposals);
  const int best = SelectWinner(proposals);
  scores_.clear();
  for (const Proposal& p : proposals) scores_.push_back(p.score);
  const Proposal& winner = proposals[best];
  RefineSummary& summary = result.summary;
  summary.refiner = std::string(name());
  summary.status = RefineStatus::kSuccess;
  summary.num_candidates = static_cast<int>(proposals.size());
  summary.winner = best;
  summary.winner_name = winner.name;
  summary.objective_before = options_.include_sample ? proposals[0].score.score : 0.0;
  summary.objective_after = winner.score.score;
  summary.iterations = static_cast<int>(proposals.size());
  const bool brake = options_.emergency_brake &&
                     winner.score.first_at_fault_time <= options_.brake_time &&
                     input.ego.speed() <= options_.brake_max_speed;
  if (brake) {
    const Polyline& path = winner.path ? *winner.path : centerline_;
    result.trajectory = BrakingProposal(path, input, options_.brake_decel, steps, options_.dt);
    result.trajectory.start_time = request.sample->start_time;
    summary.winner_name = "emergency_brake(" + winner.name + ")";
  } else if (winner.raw) {
    result.trajectory = *winner.raw;
    summary.returned_input = winner.raw == request.sample;
  } else {
    result.trajectory = winner.trajectory;  // the proposal, as PDM-Closed outputs it
    result.trajectory.start_time = request.sample->start_time;
  }
  summary.time_ms = SteadyNowMs() - start;
  return result;
}

}  // namespace g2dp
