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
// the road lanelets. Node lat/lon are projected with Lanelet2's scaled spherical Mercator around
// the origin (lat0, lon0) of meta_data.csv:
//   x = s R (lon - lon0),  y = s R (ln tan(pi/4 + lat/2) - ln tan(pi/4 + lat0/2)),
//   s = cos(lat0), R = 6378137 m, angles in radians.
//
// Tracks. Columns are found by header name (track_id, frame_id, timestamp_ms, agent_type, x, y,
// vx, vy required; psi_rad, length, width optional: heading from the velocity, default boxes
// 4 x 2 m for vehicles and 0.6 x 0.6 m for pedestrians). Car / truck / bus / motorcycle ->
// vehicle, bicycle, pedestrian. Timestamps must be multiples of the frame period (10 Hz) and
// increase along a track; a row repeating its track's last timestamp is dropped (k733 has some).
//
// Scenes. Every car whose track covers the history and at least min_ego_future_s after it can be
// the ego: its track is the expert log (box centre moved to the rear axle; the ego box is the
// recorded box), the others are replayed. Windows of window_s (15 s) follow each other along the
// ego's track. The route is the sequence of lanes the ego drove (map-matched poses, gaps closed by
// a route search); the goal is the ego's last pose in the window. An agent whose track ends is
// invalid from then on (it leaves the scene).
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"
#include "scenarios/importer_common.h"

namespace g2dp {

struct InteractionImportOptions {
  int history_frames = 20;           // frames of recorded history before the start
  double window_s = 15.0;            // scene length after the start, s
  double min_ego_future_s = 8.0;     // an ego needs at least this much track after the start, s
  double min_ego_distance_m = 10.0;  // and must drive at least this far in the window
  double lane_change_cost_m = 20.0;  // route search: cost of a lane change

  template <typename V>
  void Visit(V& v) {
    v("history_frames", history_frames, "recorded frames before the start");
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
  std::string location;  // e.g. "K729"; empty when unknown
};

// Scaled spherical Mercator (see above): lat/lon (deg) -> local metres around the origin.
Vec2 ProjectLatLon(double lat, double lon, double origin_lat, double origin_lon);

// The Lanelet2 map. Throws ScenarioFormatError naming the file and line on malformed XML,
// missing nodes / ways, lanelets without bounds.
Map ReadLanelet2Map(const std::string& osm_path, const RecordingInfo& info);

// meta_data.csv rows by their `id` (e.g. "000"); throws ScenarioFormatError on bad rows.
std::vector<std::pair<std::string, RecordingInfo>> ReadRecordingMeta(const std::string& csv_path);

// The scenes of one track file on `map`. `recording` names the scenes
// ("<recording>_<file number>_ego<id>_<window>"). Throws ScenarioFormatError naming the file and
// line on missing columns, bad numbers, unknown agent types and an inconsistent frame rate.
std::vector<Scenario> ImportInteractionTracks(const std::string& csv_path, const Map& map,
                                              const RecordingInfo& info,
                                              const std::string& recording,
                                              const InteractionImportOptions& options = {});

// Every recording of a dataset folder (layout above): bad files are reported in `report` and
// skipped, invalid initial states filtered and counted.
std::vector<Scenario> ImportInteractionDataset(const std::string& folder,
                                               const InteractionImportOptions& options,
                                               ImportReport* report);

}  // namespace g2dp
