// Shared pieces of the scenario type builders and situation checks (scenario_types_*.cc).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "scenarios/scenario_checks.h"
#include "scenarios/scenario_types.h"
#include "scenarios/scene_builder.h"

namespace g2dp {

// A straight or curved road scene with the ego in forward lane `ego_lane` at rear-axle arc
// length `ego_s` (frame 0) and traffic on every lane except a reserved stretch around the ego.
struct RoadScene {
  RoadOptions road;
  int ego_lane = 0;
  double ego_s = 40.0;
  double ego_speed = 10.0;
  double density = 2.0;          // vehicles per 100 m per lane
  double reserve_ahead = 40.0;   // free stretch of the ego lane ahead of the ego (m)
  double reserve_behind = 15.0;  // free stretch behind (m)
  int walkers = 2;
  bool cyclists = true;
};

// Builds the layout, places the ego and the traffic; returns the ego's path.
std::shared_ptr<const LanePath> BuildRoadScene(SceneBuilder& b, RoadScene& scene);
// Road length for a scene at this speed limit: enough for 17 s of driving and the traffic ahead.
double RoadLengthFor(double speed_limit, double ego_s);
// Places a lead on `path` with its rear `gap` metres ahead of the ego's front; returns its id
// (-1 when it could not be placed).
int AddLead(SceneBuilder& b, const std::shared_ptr<const LanePath>& path, double gap, double v,
            bool long_vehicle);
// A vehicle in the lane next to the ego (side +1: right of it, -1: left) that cuts in front of
// it from time `t` (s); returns its id or -1.
int AddCutIn(SceneBuilder& b, int side, double t);
// Random gentle curves along a road of this length (none with probability 1 - p).
std::vector<RoadCurve> GentleCurves(Sampler& rng, double length, double p, double min_radius);

// Situation-check helpers on a finished scenario.
const Agent* AgentById(const Scenario& sc, int id);
double EgoSpeed(const Scenario& sc, int frame);
// Frames from the start on which `agent` is ahead of the ego on its path within `max_gap`.
int FramesAhead(const Scenario& sc, const EgoPathFrame& path, const Agent& agent, double max_gap,
                double lateral, double min_ego_speed);
bool Fail(std::string* why, const std::string& message);

}  // namespace g2dp

namespace g2dp {

using BuildFn = std::function<void(SceneBuilder&)>;
using CheckFn = std::function<bool(const Scenario&, const ScenarioFacts&, std::string*)>;

inline void RegisterType(ScenarioTypeRegistry& r, const std::string& name,
                         const std::string& family, const std::string& doc, BuildFn build,
                         CheckFn check) {
  r.Register(name, doc, [=]() {
    auto t = std::make_unique<ScenarioType>();
    t->name = name;
    t->family = family;
    t->build = build;
    t->check = check;
    return t;
  });
}

}  // namespace g2dp
