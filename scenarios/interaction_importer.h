// INTERACTION-format recordings (CSV tracks + Lanelet2 OSM maps; TAF-BW uses the same schema)
// -> g2dp scenarios.
//
// Layout of a dataset folder DIR (as the INTERACTION scripts and TAF-BW ship it):
//   DIR/maps/<recording>.osm
//   DIR/recorded_trackfiles/<recording>/vehicle_tracks_NNN.csv (and pedestrian_tracks_NNN.csv)
//   DIR/recorded_trackfiles/<recording>/meta_data.csv   (optional: origin, frame rate, location)
// (or the same under DIR/datasets/, as TAF-BW ships it).
//
// Map. Lanelet2 `type=lanelet` relations: subtype road (or none) -> lanes (bounds aligned so both
// run in the direction of travel, left bound on the left; successors where the end points of
// both bounds meet the start points of another lanelet's within 0.3 m; a lanelet sharing its
// right bound way with another's left bound, in the same direction, is its right neighbour);
// crosswalk -> crosswalks; walkway and bikelane -> walkways. The drivable area is the union of
// the road lanelets and the junction areas: where road lanelets cross (headings more than 30
// degrees apart), the convex hull of the crossing stretches (widened by half a lane, grouped by
// 10 m single linkage) is an intersection, and drivable (Lanelet2 lanelets cover only the lanes'
// paths through a junction; nuPlan's drivable area includes the junction box). Road-border ways
// are not stored (the map format has no layer for them). Node lat/lon are projected with Lanelet2's
// scaled spherical Mercator around the origin (lat0, lon0) of meta_data.csv:
//   x = s R (lon - lon0),  y = s R (ln tan(pi/4 + lat/2) - ln tan(pi/4 + lat0/2)),
//   s = cos(lat0), R = 6378137 m, angles in radians.
//
// Tracks. Columns are found by header name (track_id, frame_id, timestamp_ms, agent_type, x, y,
// vx, vy required; psi_rad, length, width optional: heading from the velocity, default boxes
// 4 x 2 m for vehicles, 1.8 x 0.6 m for bicycles and 0.6 x 0.6 m for pedestrians). Agent types,
// any case: car, van, truck, bus, motorcycle, motorbike -> vehicle (the scene model has no
// motorcycle type); bike, bicycle, cyclist -> bicycle; pedestrian; INTERACTION's
// pedestrian/bicycle -> bicycle when the track's 90th-percentile speed exceeds 3 m/s, else
// pedestrian. Any other type is kept as a vehicle (the conservative type) with a warning naming
// file, line and type, and never drives an ego. Timestamps must be multiples of the frame period
// (10 Hz) and increase along a track; a row repeating its track's last timestamp is dropped (k733
// has some). Where a track moves (> 1 m/s by position differences), a recorded velocity pointing
// against the motion is replaced by the position difference and a heading more than 90 degrees off
// the motion is turned by pi (k733_2018-05-02 records its velocities against the motion); a car
// standing (<= 1 m/s) keeps the heading of its last moving row, or of its first before it moves
// (psi jitters, or is 0, at rest).
//
// Signals. A recording folder with signal_phases_NNN.csv and a MAP .kml gets per-frame
// traffic-light states on the lanes the signal groups control (rules: interaction_signals.h).
//
// Scenes. Every recorded vehicle of a known type whose track covers the history and at least
// min_ego_future_s after it can be the ego: its track is the expert log (positions and headings
// smoothed by a 1 s cubic Savitzky-Golay filter, velocities its derivatives, accelerations the
// second derivative of a 3 s cubic fit: roadside-sensor tracks jitter by about 0.1 m per frame; box
// centre moved to the rear axle; the ego box is the recorded box), the others are replayed. Windows
// of window_s (15 s) follow each other along the ego's track. The route is the sequence of lanes
// the ego drove (map-matched poses, gaps closed by a route search; where it changes lanes, a route
// to the same final roadblock with fewer lane changes replaces it); the goal is the ego's last pose
// in the window. An agent whose track ends is invalid from then on (it leaves the scene).
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"
#include "scenarios/importer_common.h"

namespace g2dp {

struct RecordingSignals;  // interaction_signals.h

struct InteractionImportOptions {
  int history_frames = 20;           // frames of recorded history before the start
  double window_s = 15.0;            // scene length after the start, s
  double min_ego_future_s = 8.0;     // an ego needs at least this much track after the start, s
  double min_ego_distance_m = 10.0;  // and must drive at least this far in the window
  double lane_change_cost_m = 20.0;  // route search: cost of a lane change
  // Replayed agents' positions smoothed by a cubic Savitzky-Golay filter over this many frames
  // (0 or odd >= 5; 0, the default: as recorded, as nuPlan replays its logs). For experiments on
  // the tracking jitter of recorded neighbours (docs/recorded_data.md).
  int agent_smooth_frames = 0;

  template <typename V>
  void Visit(V& v) {
    v("history_frames", history_frames, "recorded frames before the start");
    v("agent_smooth_frames", agent_smooth_frames,
      "smooth replayed agents over this many frames (odd, >= 5; 0: as recorded)");
    v("window_s", window_s, "scene length after the start (s)");
    v("min_ego_future_s", min_ego_future_s, "shortest ego track after the start (s)");
    v("min_ego_distance_m", min_ego_distance_m, "an ego must move at least this far (m)");
    v("lane_change_cost_m", lane_change_cost_m, "route search: cost of a lane change (m)");
  }
  bool IsValid(std::string* error) const;
};

// Where a recording's coordinates come from.
struct RecordingInfo {
  double origin_lat = 0.0;  // deg
  double origin_lon = 0.0;
  double frame_rate_hz = 10.0;
  std::string location;          // e.g. "K729"; empty when unknown
  double speed_limit_mps = 0.0;  // speedLimit_kmh / 3.6 for every road lane; 0 = unknown
};

// Scaled spherical Mercator (see above): lat/lon (deg) -> local metres around the origin.
Vec2 ProjectLatLon(double lat, double lon, double origin_lat, double origin_lon);

// The Lanelet2 map; every road lane gets info.speed_limit_mps. Throws ScenarioFormatError naming
// the file and line on malformed XML, unknown top-level elements (other than node, way,
// relation, bounds), missing nodes / ways, lanelets without bounds, a lat / lon that is not a
// number in range, a node more than 50 km from the recording origin and a lanelet bound longer
// than 2 km.
Map ReadLanelet2Map(const std::string& osm_path, const RecordingInfo& info);

// meta_data.csv rows by their `id` (e.g. "000"): frameRate_hz, originLat, originLon required;
// locationId and speedLimit_kmh optional. Throws ScenarioFormatError on bad rows.
std::vector<std::pair<std::string, RecordingInfo>> ReadRecordingMeta(const std::string& csv_path);

// The scenes of one track file on `map`. `recording` names the scenes
// ("<recording>_<file number>_ego<id>_<window>"). Throws ScenarioFormatError naming the file and
// line on missing columns, bad numbers, timestamps off the frame grid and non-positive boxes.
// Unknown agent types are warnings "<file>:<line>: unknown agent_type '<name>', kept as a
// vehicle" (once per name) in report->warnings, or on stderr without a report. When `report` is
// given, candidate windows that make no scene are counted in report->windows_skipped ("ego moves
// < min_ego_distance_m", "ego track has a gap"). With `signals`, every scene gets their traffic
// lights with states for its frames (interaction_signals.h).
std::vector<Scenario> ImportInteractionTracks(const std::string& csv_path, const Map& map,
                                              const RecordingInfo& info,
                                              const std::string& recording,
                                              const InteractionImportOptions& options = {},
                                              ImportReport* report = nullptr,
                                              const RecordingSignals* signals = nullptr);

// Every recording of a dataset folder (layout above): bad files are reported in `report` and
// skipped, invalid initial states filtered and counted.
std::vector<Scenario> ImportInteractionDataset(const std::string& folder,
                                               const InteractionImportOptions& options,
                                               ImportReport* report);

}  // namespace g2dp
