// Signal phases of an INTERACTION-format recording (TAF-BW's SPaT + MAP layout) -> per-frame
// traffic-light states of the Lanelet2 lanes they control.
//
// Files in the recording folder (TAF-BW README, "SPaT and MAP Data"):
//   signal_phases_NNN.csv  columns signal_group_id, timestamp_ms, movement_state: the state of
//                          each signal group on the clock of vehicle_tracks_NNN.csv
//   <any name>.kml         the intersection's MAP lanes: Placemarks with a LineString
//   (lon,lat[,alt]
//                          per point, starting at the stop line / the intersection exit) and
//                          ExtendedData Source (the lane's id), Sink (ids of the lanes it leads
//                          into) and SignalGroup (the group controlling each sink, parallel to
//                          Sink)
//
// Rules:
// - movement_state (SAE J2735 MovementPhaseState; any case, words joined by '_', '-' or nothing):
//   stop-and-remain, stop-then-proceed, pre-movement (red-amber) -> red;
//   permissive- / protected-movement-allowed -> green; permissive- / protected-clearance,
//   caution-conflicting-traffic -> yellow; unavailable, dark -> unknown. Any other value, a bad
//   number or a timestamp off the frame grid is a ScenarioFormatError naming file, line and column.
// - A group's state at a frame is that of its latest row at or before the frame when that row is
//   at most kMaxPhaseHoldS old, else unknown (a repeated row replaces the earlier one).
// - One light per connection source -> sink with a signal group. Its ingress lane is the road lane
//   containing the point 2 m (at most half its length) up the source lane from its first point,
//   heading to the stop line within 45 degrees; its egress lane the road lane 2 m down the sink
//   lane, heading away. It controls the lanes of the shortest lane-graph route from ingress to
//   egress, the egress lane excluded, and the ingress lane only when every connection from that
//   source has the same group (else the state depends on the movement, which the lane does not
//   know); where ingress and egress are one lanelet (a slip lane), that lanelet. Stop line: the
//   source's first point, heading to the intersection. Source or sink lanes shorter than
//   kMinSignalLaneM are pedestrian crossings (TAF-BW draws them as 1-2 m stubs) and give no light;
//   a connection whose lanes are not found or not linked is a warning and gives no light.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/map.h"
#include "scenarios/interaction_importer.h"

namespace g2dp {

constexpr double kMaxPhaseHoldS = 1.0;   // a phase row holds at most this long, s
constexpr double kMinSignalLaneM = 5.0;  // shorter MAP lanes are pedestrian crossings, m

// One MAP connection: lane `source` leads into lane `sink`, controlled by `signal_group`.
struct SignalConnection {
  int source = 0;
  int sink = 0;
  int signal_group = 0;
  std::vector<Vec2> source_line;  // projected points, from the stop line outwards
  std::vector<Vec2> sink_line;    // projected points, from the intersection exit outwards
};

// Connections with a signal group from a MAP .kml, points projected around info's origin.
// Throws ScenarioFormatError naming the file and line on malformed XML, a lane without a Source,
// bad coordinates or ids, and Sink / SignalGroup lists of different lengths.
std::vector<SignalConnection> ReadSignalMap(const std::string& kml_path, const RecordingInfo& info);

// Recorded states per signal group, sorted by frame step (timestamp / frame period).
struct SignalPhases {
  std::map<int, std::vector<std::pair<long, TrafficLightState>>> by_group;
  double frame_rate_hz = 10.0;
  // The rule above; kUnknown for a group without rows.
  TrafficLightState At(int group, long step) const;
};

// signal_phases_NNN.csv (rules above).
SignalPhases ReadSignalPhases(const std::string& csv_path, double frame_rate_hz);

// A light on the map (lanes and stop line, no states yet) and the group that drives it.
struct SignalLight {
  TrafficLight light;
  int signal_group = 0;
};

// The lights of the connections on `map` (ids 1..n); dropped connections are appended to
// `warnings` as "<kml_name>: connection <source> -> <sink>: <why>".
std::vector<SignalLight> LinkSignals(const std::vector<SignalConnection>& connections,
                                     const Map& map, const std::string& kml_name,
                                     std::vector<std::string>* warnings);

// What one track file's scenes need: the linked lights and the file's phases.
struct RecordingSignals {
  std::vector<SignalLight> lights;
  SignalPhases phases;
};

// Lights with states for scene frames 0..n-1, frame k = step first_step + k; lights whose states
// are all unknown in the window are left out.
std::vector<TrafficLight> LightsForWindow(const RecordingSignals& signals, long first_step, int n);

}  // namespace g2dp
