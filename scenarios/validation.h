// Semantic checks of a scenario that the file format cannot express: a scenario may be well
// formed and still unusable (agents overlapping at the start, the ego off the road, a route
// whose lanes do not connect). Used by `g2dp scenarios validate`, the generator and importers.
//
//   for (const std::string& problem : ValidateScenario(scenario)) std::cerr << problem << "\n";
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"

namespace g2dp {

struct ValidationOptions {
  // Boxes closer than this (SignedDistance < -overlap_tolerance) count as overlapping, m.
  double overlap_tolerance = 0.05;
  // How far the ego rear axle may be from the first route lane's centreline, m.
  double max_start_offset_from_route = 5.0;
  // Tolerance when comparing the expert log with ego_initial and the frame times.
  double log_tolerance = 1e-6;

  template <typename V>
  void Visit(V& v) {
    v("overlap_tolerance", overlap_tolerance, "penetration (m) above which boxes overlap");
    v("max_start_offset_from_route", max_start_offset_from_route,
      "max distance (m) of the ego start from the first route lane's centreline");
    v("log_tolerance", log_tolerance, "tolerance for expert-log consistency checks");
  }
  bool IsValid(std::string* error) const;
};

// Problems found at the start frame, one sentence each (empty when none):
// - two agents' boxes overlap (pedestrian-pedestrian pairs excepted), or the ego box overlaps
//   an agent;
// - the ego, a vehicle or a bicycle has its box centre off the drivable area (bicycles may also
//   be on walkways); a pedestrian is off the drivable area, the crosswalks and the walkways;
//   static objects may be anywhere;
// - the route is empty, names a lane twice, or consecutive route lanes are neither successor
//   nor left/right neighbour of each other; the ego start is far from the first route lane;
// - the expert log (when present) does not start at ego_initial at the start frame, or its times
//   are not (k - history_frames) dt.
std::vector<std::string> ValidateScenario(const Scenario& scenario,
                                          const ValidationOptions& options = {});

// The same checks with each problem's kind and whether it involves the ego, so that importers can
// filter invalid initial states (ego in collision or off the road) but keep recorded noise.
enum class ProblemKind { kOverlap, kOffRoad, kRoute, kExpertLog };
struct ScenarioProblem {
  ProblemKind kind = ProblemKind::kOverlap;
  bool involves_ego = false;
  std::string message;
};
std::vector<ScenarioProblem> FindScenarioProblems(const Scenario& scenario,
                                                  const ValidationOptions& options = {});

}  // namespace g2dp
