// What the importers of recorded data (CommonRoad, INTERACTION / Lanelet2) share: lanes built
// from left/right bounds, routes searched on the lane graph, the XML error location, and the
// filter for invalid initial states with its counts.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/scenario.h"

namespace g2dp {

// What an import of many files produced: scenarios (windows) made, of which some were kept and
// some filtered out because their initial state is invalid; candidate windows not made at all
// (e.g. an ego that does not move); files that failed (reported and skipped).
struct ImportReport {
  int files_read = 0;
  int scenarios_kept = 0;
  int scenarios_filtered = 0;
  std::vector<std::string> file_errors;  // "<file>: <message>", one per skipped file
  std::vector<std::string> filtered;     // "<scenario id>: <reason>"
  // Input that was read with a conservative choice ("<file>:<line>: unknown agent_type 'X', kept
  // as a vehicle") or left out (a signal connection without lanes); the import goes on.
  std::vector<std::string> warnings;
  // Filtered scenarios per reason class ("ego overlaps an agent", "ego off the drivable area",
  // "no usable route"), and candidate windows skipped before a scenario was made, per reason.
  std::map<std::string, int> filtered_by_reason;
  std::map<std::string, int> windows_skipped;

  int scenarios_made() const { return scenarios_kept + scenarios_filtered; }
  void Merge(const ImportReport& other);
  // "N files read, K scenarios kept, F filtered (invalid initial state: r1 n1, ...), E files
  // failed; M windows made, S candidate windows skipped (r n, ...)[, W warnings]".
  std::string Summary() const;
};

// Appends `warnings` to report->warnings, or prints each as "warning: <text>" on stderr when
// `report` is null.
void AddWarnings(const std::vector<std::string>& warnings, ImportReport* report);

// A lane from its left and right bounds (same direction of travel). When their point counts
// differ both are resampled to the larger count by arc length. Centreline c_i = (l_i + r_i) / 2
// (repeated points dropped), width = mean_i |l_i - r_i|. Returns false when the bounds are
// degenerate (fewer than 2 distinct centreline points).
bool LaneFromBounds(int id, std::vector<Vec2> left, std::vector<Vec2> right, Lane* lane);

// Groups lanes joined by left/right neighbour links into roadblocks: roadblock_id = the smallest
// lane id of the group. Call after the neighbour links are set.
void AssignRoadblocks(Map* map);

// The drivable area as one polygon per lane (their union is drivable).
void SetDrivableAreaFromLanes(Map* map);

// Shortest route from `start` to any lane in `goals` on the lane graph: an edge to a successor
// costs the current lane's length, an edge to a same-direction neighbour costs
// `lane_change_cost_m`. Empty when no goal is reachable.
std::vector<int> FindRoute(const Map& map, int start, const std::set<int>& goals,
                           double lane_change_cost_m);

// Every lane in the roadblock of one of `lanes` (the lanes themselves included).
std::set<int> RoadblockLanes(const Map& map, const std::set<int>& lanes);

// Number of consecutive route lanes joined by a neighbour link (lane changes) rather than by a
// successor link.
int CountLaneChanges(const Map& map, const std::vector<int>& route);

// Follows successors from `start` (choosing the one whose initial heading turns least) until the
// route is at least `min_length_m` long or no successor remains.
std::vector<int> FollowLanes(const Map& map, int start, double min_length_m);

// The lane for a pose: a lane whose polygon contains the point with the heading closest to the
// pose's, else Map::NearestLane within `max_distance`; -1 when none.
int LaneForPose(const Map& map, const Pose2& pose, double max_distance = 5.0);

// How far (m) an ego box corner may be outside the drivable area at the start: nuPlan's
// drivable-area threshold, so that no kept scene fails drivable_area_compliance at t = 0 whatever
// the planner does.
constexpr double kMaxStartCornerOutside = 0.3;

// Slowest usable ego start, m/s: below it the ego starts backwards (a recorded car standing with
// position jitter, whose smoothed track creeps back; k733_2018-05-02_000_ego489_4 starts at -0.7).
constexpr double kMinStartSpeed = -0.5;

// True when the scenario's initial state is usable: every ego box corner within
// kMaxStartCornerOutside of the drivable area, a start speed of at least kMinStartSpeed, no ego
// overlap with an agent, the ego's centre on the drivable area and a usable route at the start
// frame (ValidateScenario's ego and route problems). Otherwise counts it in `report` with the
// reason ("ego box off the drivable area", "ego starts backwards", "ego overlaps an agent", "ego
// off the drivable area", "no usable route").
bool KeepImportedScenario(const Scenario& scenario, ImportReport* report);

// 1-based line number of byte `offset` in `text`.
int LineOfOffset(const std::string& text, std::ptrdiff_t offset);

}  // namespace g2dp
