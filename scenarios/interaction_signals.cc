// Signal phases and their lanes (see interaction_signals.h).
#include "scenarios/interaction_signals.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "scenarios/csv_reader.h"
#include "scenarios/importer_common.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

using interaction_internal::CsvReader;

constexpr double kProbeM = 2.0;            // lane probes 2 m from the line's first point
constexpr double kMaxProbeTurn = kPi / 4;  // a probe's lane heads within 45 degrees
constexpr double kNoLaneChangeCost = 1e4;  // routes between ingress and egress: no hops

// J2735 MovementPhaseState, normalised: lower case, separators dropped.
bool PhaseState(const std::string& text, TrafficLightState* state) {
  std::string key;
  for (unsigned char c : text) {
    if (std::isalnum(c)) key += static_cast<char>(std::tolower(c));
  }
  static const std::map<std::string, TrafficLightState> kStates = {
      {"stopandremain", TrafficLightState::kRed},
      {"stopthenproceed", TrafficLightState::kRed},
      {"premovement", TrafficLightState::kRed},
      {"permissivemovementallowed", TrafficLightState::kGreen},
      {"protectedmovementallowed", TrafficLightState::kGreen},
      {"permissiveclearance", TrafficLightState::kYellow},
      {"protectedclearance", TrafficLightState::kYellow},
      {"cautionconflictingtraffic", TrafficLightState::kYellow},
      {"unavailable", TrafficLightState::kUnknown},
      {"dark", TrafficLightState::kUnknown}};
  const auto it = kStates.find(key);
  if (it == kStates.end()) return false;
  *state = it->second;
  return true;
}

// The road lane under the point `kProbeM` along `line` from its first point, heading along the
// line (`inward`: against it), within kMaxProbeTurn; -1 when none.
int ProbeLane(const Map& map, const std::vector<Vec2>& line, bool inward) {
  const Polyline poly(line);
  const Pose2 at = poly.PoseAt(std::min(kProbeM, 0.5 * poly.length()));
  const double heading = inward ? WrapAngle(at.heading + kPi) : at.heading;
  int best = -1;
  double best_turn = kMaxProbeTurn;
  for (int id : map.LanesContaining(at.position())) {
    const Polyline& c = map.FindLane(id)->centerline;
    const double turn =
        std::abs(WrapAngle(c.HeadingAt(c.Project(at.position()).arc_length) - heading));
    if (turn < best_turn) {
      best_turn = turn;
      best = id;
    }
  }
  return best;
}

// Sources whose connections do not all share one signal group.
std::set<int> MixedSources(const std::vector<SignalConnection>& connections) {
  std::map<int, std::set<int>> groups;
  for (const SignalConnection& c : connections) groups[c.source].insert(c.signal_group);
  std::set<int> mixed;
  for (const auto& [source, g] : groups) {
    if (g.size() > 1) mixed.insert(source);
  }
  return mixed;
}

}  // namespace

TrafficLightState SignalPhases::At(int group, long step) const {
  const auto it = by_group.find(group);
  if (it == by_group.end()) return TrafficLightState::kUnknown;
  const auto& rows = it->second;
  auto after = std::upper_bound(rows.begin(), rows.end(), step,
                                [](long s, const auto& row) { return s < row.first; });
  if (after == rows.begin()) return TrafficLightState::kUnknown;
  const auto& row = *(after - 1);
  const long max_hold = std::lround(kMaxPhaseHoldS * frame_rate_hz);
  return step - row.first <= max_hold ? row.second : TrafficLightState::kUnknown;
}

SignalPhases ReadSignalPhases(const std::string& csv_path, double frame_rate_hz) {
  CsvReader csv(csv_path, ReadFileMaybeGzipped(csv_path));
  csv.Require({"signal_group_id", "timestamp_ms", "movement_state"});
  SignalPhases phases;
  phases.frame_rate_hz = frame_rate_hz;
  const double period_ms = 1000.0 / frame_rate_hz;
  std::map<int, std::map<long, TrafficLightState>> rows;
  while (csv.Next()) {
    const double group = csv.Number("signal_group_id");
    if (group != std::floor(group) || std::abs(group) > 1e9) {
      csv.Fail(csv.line(),
               "column 'signal_group_id': not an integer '" + csv.Text("signal_group_id") + "'");
    }
    const double ms = csv.Number("timestamp_ms");
    const long step = std::lround(ms / period_ms);
    if (std::abs(step * period_ms - ms) > 1.0) {
      csv.Fail(csv.line(), "column 'timestamp_ms': " + csv.Text("timestamp_ms") +
                               " ms is not on the frame grid");
    }
    TrafficLightState state;
    if (!PhaseState(csv.Text("movement_state"), &state)) {
      csv.Fail(csv.line(),
               "column 'movement_state': unknown state '" + csv.Text("movement_state") + "'");
    }
    rows[static_cast<int>(group)][step] = state;
  }
  for (const auto& [group, by_step] : rows) {
    phases.by_group[group].assign(by_step.begin(), by_step.end());
  }
  return phases;
}

std::vector<SignalLight> LinkSignals(const std::vector<SignalConnection>& connections,
                                     const Map& map, const std::string& kml_name,
                                     std::vector<std::string>* warnings) {
  const std::set<int> mixed = MixedSources(connections);
  std::vector<SignalLight> lights;
  for (const SignalConnection& c : connections) {
    const std::string what = kml_name + ": connection " + std::to_string(c.source) + " -> " +
                             std::to_string(c.sink) + ": ";
    if (Polyline(c.source_line).length() < kMinSignalLaneM ||
        Polyline(c.sink_line).length() < kMinSignalLaneM) {
      continue;  // a pedestrian crossing
    }
    const int ingress = ProbeLane(map, c.source_line, true);
    const int egress = ProbeLane(map, c.sink_line, false);
    if (ingress == -1 || egress == -1) {
      warnings->push_back(what + "no road lane along its " + (ingress == -1 ? "source" : "sink") +
                          " lane; no light");
      continue;
    }
    // One lanelet from the stop line to the exit (a slip lane) is the movement's own lane.
    const std::vector<int> route = ingress == egress
                                       ? std::vector<int>{ingress, egress}
                                       : FindRoute(map, ingress, {egress}, kNoLaneChangeCost);
    if (route.size() < 2) {
      warnings->push_back(what + "lanes " + std::to_string(ingress) + " and " +
                          std::to_string(egress) + " are not linked; no light");
      continue;
    }
    SignalLight s;
    s.signal_group = c.signal_group;
    s.light.id = static_cast<int>(lights.size() + 1);
    s.light.lane_ids.assign(route.begin() + (mixed.count(c.source) ? 1 : 0), route.end() - 1);
    if (ingress == egress) s.light.lane_ids = {ingress};
    if (s.light.lane_ids.empty()) continue;  // ingress straight into egress, movement unknown
    s.light.stop_line_center = c.source_line.front();
    s.light.stop_line_heading = WrapAngle(Polyline(c.source_line).HeadingAt(0.0) + kPi);
    lights.push_back(std::move(s));
  }
  return lights;
}

std::vector<TrafficLight> LightsForWindow(const RecordingSignals& signals, long first_step, int n) {
  std::vector<TrafficLight> out;
  for (const SignalLight& s : signals.lights) {
    TrafficLight light = s.light;
    light.states.resize(n);
    bool known = false;
    for (int k = 0; k < n; ++k) {
      light.states[k] = signals.phases.At(s.signal_group, first_step + k);
      known = known || light.states[k] != TrafficLightState::kUnknown;
    }
    if (known) out.push_back(std::move(light));
  }
  return out;
}

}  // namespace g2dp
