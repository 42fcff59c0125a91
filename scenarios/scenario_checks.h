// Checks of generated scenarios, computed from the scenario alone (plus ScenarioFacts for the
// situation checks): collisions over the whole log, drivable-area membership, traffic-light
// compliance and the expert's comfort kinematics by nuPlan's Savitzky-Golay rules
// (nuplan_metrics.md 2.8), and small geometric helpers the per-type situation checks use.
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"

namespace g2dp {

// The six comfort series of nuPlan (lon / lat acceleration, lon jerk, jerk magnitude, yaw rate,
// yaw acceleration) from the expert log, over frames [start_frame, last], filtered by
// core/savitzky_golay.h with nuPlan's windows (8 / 15 / 5).
struct ComfortSeries {
  std::vector<double> lon_accel, lat_accel, lon_jerk, jerk, yaw_rate, yaw_accel;
};
ComfortSeries ExpertComfortSeries(const Scenario& scenario);
// Empty when every series stays strictly inside nuPlan's bounds, else the first violation.
std::string ComfortViolation(const ComfortSeries& series);

// Box of the ego at a frame (from the rear-axle expert log).
OrientedBox EgoBoxAt(const Scenario& scenario, int frame);

struct CheckOptions {
  bool ego_may_collide = false;  // imperfect experts may touch others
};
// Problems over all frames: overlapping boxes (pedestrian pairs excepted), vehicles and cyclists
// off the drivable area, pedestrians off walkways / crosswalks / drivable area, vehicles (ego
// included) crossing a stop line while its light is red. Empty when none.
std::vector<std::string> CheckGeneratedScenario(const Scenario& scenario,
                                                const CheckOptions& options);

// Agents whose front crosses a red stop line: "agent 12 frame 40 light 3". The ego is agent -1.
std::vector<std::string> RedLightViolations(const Scenario& scenario);

// Geometry of an agent relative to the expert's driven path (the expert log's rear-axle
// positions, extended 80 m straight past the end).
class EgoPathFrame {
 public:
  explicit EgoPathFrame(const Scenario& scenario);
  // Arc length of the ego at a frame.
  double EgoS(int frame) const { return ego_s_[frame]; }
  // Projection of a point: arc length and lateral offset.
  void Project(const Vec2& p, double* s, double* d) const;
  // Gap from the ego front to the agent's centre along the path when the agent is within
  // `lateral` of the path ahead; negative when not ahead / not on the path.
  double GapAhead(const Agent& agent, int frame, double lateral) const;

 private:
  const Scenario& scenario_;
  Polyline path_;
  std::vector<double> ego_s_;
};

}  // namespace g2dp
