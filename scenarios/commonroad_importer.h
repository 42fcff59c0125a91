// CommonRoad XML (formats 2018b and 2020a, plain or gzipped) -> g2dp scenarios.
//
// - Lanelets become lanes: left/right bounds, centreline = midpoints of the bounds, successors /
//   predecessors, same-direction adjacency as neighbours (opposite-direction adjacency is
//   dropped), speed limits from <speedLimit> (2018b) or speed-limit traffic signs (2020a:
//   trafficSignID R2-1 / 274 with the value in m/s). Lanelets that an <intersection> lists as a
//   successor (left / straight / right) are connectors of that intersection, whose polygon is the
//   convex hull of its connectors. Traffic lights (2020a) give per-frame states from their cycle.
// - The drivable area is the union of the lanelets (one polygon per lanelet).
// - Dynamic obstacles become agents with their recorded states (CommonRoad's velocity is the
//   speed along the orientation, so vx = v cos(theta), vy = v sin(theta)); static obstacles are
//   valid throughout. Car, truck, bus, motorcycle, taxi, priorityVehicle, train -> vehicle (the
//   scene model has no motorcycle type); bicycle; pedestrian; parkedVehicle, constructionZone,
//   roadBoundary, building, pillar, median_strip, unknown -> static object. Any other type is
//   kept as a vehicle (the conservative type) with a warning "<file>:<line>: <element id=...>
//   unknown obstacle type '<type>', kept as a vehicle" in report->warnings (stderr without a
//   report). Rectangles give the box; circles a square of the diameter; polygons their
//   bounding box. An agent is invalid before its first and after its last recorded state.
// - Each planning problem becomes one scenario: CommonRoad time step 0 is the start frame; there
//   are `history_frames` frames before it in which nothing was observed. The ego's initial
//   position is taken as the box centre (as for the recorded car it replaced) and moved to the
//   rear axle. There is no recorded ego solution: the expert log is empty and the route found on
//   the lanelet graph from the start lanelet to the goal lanelets (or the goal shape's lanelet;
//   without a goal position, the lanes straight ahead for 300 m; every lane in a goal lanelet's
//   roadblock counts as the goal, so the route changes lanes only where the graph forces it) is
//   the expert route along which progress is measured. The goal pose is the goal shape's centre,
//   else the middle of the goal lanelet. The goal's time and speed intervals become tags
//   "goal_time_s=a..b" (seconds after the start) and "goal_speed_mps=a..b" (the scenario format has
//   no field for them).
// - The scene lasts min(window_s, the last recorded obstacle state) after the start.
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"
#include "scenarios/importer_common.h"

namespace g2dp {

struct CommonRoadImportOptions {
  int history_frames = 20;           // unobserved frames before CommonRoad time step 0
  double window_s = 15.0;            // longest scene after the start, s
  double lane_change_cost_m = 20.0;  // route search: cost of a lane change
  double min_future_s = 1.0;         // shorter scenes are rejected
  // km/h given to every lanelet that the file gives no speed limit (0: left unknown, as the file
  // says). The NGSIM US-101 files carry none; the freeway's posted limit is 65 mph (104.6 km/h).
  double unknown_speed_limit_kmh = 0.0;

  template <typename V>
  void Visit(V& v) {
    v("history_frames", history_frames, "frames before the start (nothing observed in them)");
    v("window_s", window_s, "longest scene after the start (s)");
    v("lane_change_cost_m", lane_change_cost_m, "route search: cost of a lane change (m)");
    v("min_future_s", min_future_s, "scenes shorter than this are rejected (s)");
    v("unknown_speed_limit_kmh", unknown_speed_limit_kmh,
      "km/h for lanelets the file gives no speed limit (0: unknown)");
  }
  bool IsValid(std::string* error) const;
};

// Every planning problem of one CommonRoad file as a scenario. Throws ScenarioFormatError naming
// the file, the line and the element on malformed XML, unknown versions / shapes, missing elements,
// bad numbers and a time step other than 0.1 s. A planning problem with less than min_future_s of
// recorded traffic after its start (e.g. the set-based "S" scenarios, whose obstacles hold an
// initial state only) is counted in report->windows_skipped when `report` is given, else it throws
// too. With options.unknown_speed_limit_kmh > 0, lanelets without a limit get it, and `report`
// gets one warning per file that counts them.
// Gives every lane without a speed limit (0) `speed_limit_mps`; returns how many it changed.
// speed_limit_mps <= 0: changes nothing.
int FillUnknownSpeedLimits(double speed_limit_mps, Map* map);

std::vector<Scenario> ImportCommonRoadFile(const std::string& path,
                                           const CommonRoadImportOptions& options = {},
                                           ImportReport* report = nullptr);

// Every *.xml / *.xml.gz under `folder_or_file` (recursively, sorted): bad files are reported in
// `report` and skipped, scenes with invalid initial states (ego in collision or off the
// lanelets, no route) filtered and counted.
std::vector<Scenario> ImportCommonRoadDataset(const std::string& folder_or_file,
                                              const CommonRoadImportOptions& options,
                                              ImportReport* report);

}  // namespace g2dp
