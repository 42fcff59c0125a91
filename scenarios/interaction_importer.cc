// INTERACTION-style CSV tracks -> scenes with one recorded car as the ego (see
// interaction_importer.h).
#include "scenarios/interaction_importer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "core/savitzky_golay.h"
#include "scenarios/csv_reader.h"
#include "scenarios/interaction_signals.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;
using interaction_internal::CsvReader;

// Agent types by name (any case). Unknown names are kept as vehicles (the conservative type: the
// largest default box, at-fault rules of a car), with one warning per file and name.
enum class RecordedType { kVehicle, kBicycle, kPedestrian, kPedestrianOrBicycle, kUnknown };

RecordedType ParseType(const std::string& name) {
  std::string t = name;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* v : {"car", "van", "truck", "bus", "motorcycle", "motorbike"}) {
    if (t == v) return RecordedType::kVehicle;
  }
  if (t == "bike" || t == "bicycle" || t == "cyclist") return RecordedType::kBicycle;
  if (t == "pedestrian") return RecordedType::kPedestrian;
  if (t == "pedestrian/bicycle") return RecordedType::kPedestrianOrBicycle;
  return RecordedType::kUnknown;
}

struct TrackPoint {
  long step = 0;  // timestamp / frame period
  AgentState state;
};

struct Track {
  int id = 0;
  AgentType type = AgentType::kVehicle;
  RecordedType recorded = RecordedType::kVehicle;
  double length = 0.0;  // 0 = not in the file (default box)
  double width = 0.0;
  std::vector<TrackPoint> points;  // ordered by step
  // Only recorded cars, trucks, ... drive an ego (not a vehicle of unknown type).
  bool CanBeEgo() const { return recorded == RecordedType::kVehicle; }
};

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

double Cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// INTERACTION's "pedestrian/bicycle": a bicycle when the track's 90th-percentile recorded speed
// exceeds kCyclistSpeed, else a pedestrian.
AgentType PedestrianOrBicycle(const Track& track) {
  constexpr double kCyclistSpeed = 3.0;  // m/s, faster than a jogger
  std::vector<double> speeds;
  for (const TrackPoint& p : track.points) speeds.push_back(std::hypot(p.state.vx, p.state.vy));
  if (speeds.empty()) return AgentType::kPedestrian;
  std::sort(speeds.begin(), speeds.end());
  return speeds[speeds.size() * 9 / 10] > kCyclistSpeed ? AgentType::kBicycle
                                                        : AgentType::kPedestrian;
}

// Default box (length, width) of a type when the file has none.
std::pair<double, double> DefaultBox(AgentType type) {
  if (type == AgentType::kPedestrian) return {0.6, 0.6};
  if (type == AgentType::kBicycle) return {1.8, 0.6};
  return {4.0, 2.0};
}

// Recorded velocity and heading checked against the motion: where the track moves faster than
// kMinRepairSpeed (central differences of the positions), a recorded velocity pointing against
// the motion is replaced by the position difference, and a heading more than 90 degrees off the
// motion is turned by pi (k733_2018-05-02 records velocities against the motion and flips psi at
// some rows); a standing row keeps the last moving row's heading (psi jitters, or is 0, at rest).
void RepairDirections(double dt, Track* track) {
  constexpr double kMinRepairSpeed = 1.0;  // m/s
  std::vector<TrackPoint>& pts = track->points;
  std::vector<char> moving(pts.size(), 0);
  for (size_t i = 0; i < pts.size(); ++i) {
    const TrackPoint& a = pts[i > 0 ? i - 1 : 0];
    const TrackPoint& b = pts[std::min(i + 1, pts.size() - 1)];
    if (b.step == a.step) continue;
    const Vec2 motion = (b.state.position() - a.state.position()) / ((b.step - a.step) * dt);
    if (motion.norm() < kMinRepairSpeed) continue;
    AgentState& st = pts[i].state;
    if (motion.dot(Vec2(st.vx, st.vy)) < 0.0) {
      st.vx = motion.x();
      st.vy = motion.y();
    }
    if (std::abs(WrapAngle(st.heading - std::atan2(motion.y(), motion.x()))) > kPi / 2) {
      st.heading = WrapAngle(st.heading + kPi);
    }
    moving[i] = 1;
  }
  // A car does not turn in place: a standing row keeps the heading of the last moving row (of
  // the first one before the car first moves).
  int last = -1;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (moving[i]) last = static_cast<int>(i);
    if (!moving[i] && last >= 0) pts[i].state.heading = pts[last].state.heading;
  }
  const auto first = std::find(moving.begin(), moving.end(), 1);
  if (first == moving.end()) return;
  for (auto it = moving.begin(); it != first; ++it) {
    pts[it - moving.begin()].state.heading = pts[first - moving.begin()].state.heading;
  }
}

// The type of a track from its rows' names; unknown names warn once per file and name.
void ResolveType(Track* track) {
  if (track->recorded == RecordedType::kPedestrianOrBicycle) {
    track->type = PedestrianOrBicycle(*track);
  } else if (track->recorded == RecordedType::kBicycle) {
    track->type = AgentType::kBicycle;
  } else if (track->recorded == RecordedType::kPedestrian) {
    track->type = AgentType::kPedestrian;
  } else {
    track->type = AgentType::kVehicle;
  }
  const auto [length, width] = DefaultBox(track->type);
  if (track->length == 0.0) track->length = length;
  if (track->width == 0.0) track->width = width;
}

// Optional box column: 0 when absent or empty.
double BoxSize(const CsvReader& csv, const std::string& column) {
  if (!csv.Has(column) || csv.Text(column).empty()) return 0.0;
  const double value = csv.Number(column);
  if (!(value > 0)) csv.Fail(csv.line(), "column '" + column + "': non-positive box size");
  return value;
}

std::map<int, Track> ReadTracks(const std::string& path, const RecordingInfo& info,
                                std::vector<std::string>* warnings) {
  CsvReader csv(path, ReadFileMaybeGzipped(path));
  csv.Require({"track_id", "frame_id", "timestamp_ms", "agent_type", "x", "y", "vx", "vy"});
  const double period_ms = 1000.0 / info.frame_rate_hz;
  std::map<int, Track> tracks;
  std::set<std::string> unknown;
  while (csv.Next()) {
    const int id = static_cast<int>(csv.Number("track_id"));
    Track& track = tracks[id];
    track.id = id;
    const std::string& name = csv.Text("agent_type");
    track.recorded = ParseType(name);
    if (track.recorded == RecordedType::kUnknown && unknown.insert(name).second) {
      warnings->push_back(path + ":" + std::to_string(csv.line()) + ": unknown agent_type '" +
                          name + "', kept as a vehicle");
    }
    const double ms = csv.Number("timestamp_ms");
    const long step = std::lround(ms / period_ms);
    if (std::abs(step * period_ms - ms) > 1.0) {
      csv.Fail(csv.line(), "timestamp " + csv.Text("timestamp_ms") + " ms is not on the " +
                               std::to_string(info.frame_rate_hz) + " Hz frame grid");
    }
    if (!track.points.empty() && step == track.points.back().step) continue;  // repeated row
    if (!track.points.empty() && step < track.points.back().step) {
      csv.Fail(csv.line(), "track " + std::to_string(id) + " goes back in time");
    }
    TrackPoint p;
    p.step = step;
    p.state = {csv.Number("x"), csv.Number("y"), 0.0, csv.Number("vx"), csv.Number("vy"), true};
    p.state.heading = csv.Has("psi_rad") && !csv.Text("psi_rad").empty()
                          ? csv.Number("psi_rad")
                          : std::atan2(p.state.vy, p.state.vx);
    track.length = BoxSize(csv, "length");
    track.width = BoxSize(csv, "width");
    track.points.push_back(p);
  }
  for (auto& [id, track] : tracks) {
    ResolveType(&track);
    RepairDirections(period_ms / 1000.0, &track);
  }
  return tracks;
}

// Agent states at frames 0..n-1 where frame k is step `first_step + k`.
std::vector<AgentState> StatesInWindow(const Track& track, long first_step, int n) {
  std::vector<AgentState> states(n);
  for (const TrackPoint& p : track.points) {
    const long k = p.step - first_step;
    if (k >= 0 && k < n) states[k] = p.state;
  }
  return states;
}

// Replayed agents' positions smoothed by a cubic Savitzky-Golay filter of `window` frames over
// each run of valid frames at least that long, velocities its first derivative (heading kept);
// shorter runs stay as recorded. window 0 leaves the states as recorded.
void SmoothAgentStates(int window, double dt, std::vector<AgentState>* states) {
  if (window == 0) return;
  const int n = static_cast<int>(states->size());
  for (int a = 0; a < n;) {
    if (!(*states)[a].valid) {
      ++a;
      continue;
    }
    int b = a;
    while (b < n && (*states)[b].valid) ++b;
    if (b - a >= window) {
      std::vector<double> x, y;
      for (int k = a; k < b; ++k) {
        x.push_back((*states)[k].x);
        y.push_back((*states)[k].y);
      }
      const std::vector<double> sx = SavitzkyGolayFilter(x, window, 3, 0, dt);
      const std::vector<double> sy = SavitzkyGolayFilter(y, window, 3, 0, dt);
      const std::vector<double> vx = SavitzkyGolayFilter(x, window, 3, 1, dt);
      const std::vector<double> vy = SavitzkyGolayFilter(y, window, 3, 1, dt);
      for (int k = a; k < b; ++k) {
        AgentState& st = (*states)[k];
        st.x = sx[k - a];
        st.y = sy[k - a];
        st.vx = vx[k - a];
        st.vy = vy[k - a];
      }
    }
    a = b;
  }
}

// The ego box is the recorded one: Pacifica proportions scaled to the recorded length.
VehicleParameters EgoVehicle(const Track& track) {
  VehicleParameters v;
  const double scale = track.length / v.length();
  v.front_length *= scale;
  v.rear_length *= scale;
  v.wheel_base *= scale;
  v.cog_position_from_rear_axle *= scale;
  v.width = track.width;
  return v;
}

// Ego states from box states: positions and unwrapped headings smoothed by a cubic
// Savitzky-Golay filter over kEgoSmoothWindow samples (1 s), velocities and yaw rate its first
// derivatives; accelerations the second derivative of a cubic fit over kEgoAccelWindow samples
// (3 s), since a second derivative amplifies the position noise by 1 / (window^2.5 dt^2): over 1 s
// the roadside-sensor jitter of TAF-BW started 15 of 58 egos at -8.4 .. 17.3 m/s^2, outside
// nuPlan's comfort bounds (docs/recorded_data.md). Rotated into the body frame; the pose moved to
// the rear axle. Runs shorter than a window keep that quantity as recorded (zero derivatives).
std::vector<EgoState> EgoLog(const std::vector<AgentState>& states, const VehicleParameters& v,
                             const Scenario& s) {
  constexpr int kEgoSmoothWindow = 11;  // 1 s at 10 Hz
  constexpr int kEgoAccelWindow = 31;   // 3 s at 10 Hz
  const int n = static_cast<int>(states.size());
  const int longest_odd = n % 2 == 1 ? n : n - 1;
  std::vector<double> x(n), y(n), heading(n);
  for (int k = 0; k < n; ++k) {
    x[k] = states[k].x;
    y[k] = states[k].y;
    heading[k] = states[k].heading;
  }
  heading = UnwrapAngles(heading);
  auto smooth = [&](const std::vector<double>& f, int deriv, int window) {
    window = std::min(window, longest_odd);
    return window >= 5 ? SavitzkyGolayFilter(f, window, 3, deriv, s.dt)
                       : (deriv == 0 ? f : std::vector<double>(n, 0.0));
  };
  const int w = kEgoSmoothWindow;
  const std::vector<double> sx = smooth(x, 0, w), sy = smooth(y, 0, w), sh = smooth(heading, 0, w);
  const std::vector<double> vx = smooth(x, 1, w), vy = smooth(y, 1, w);
  const std::vector<double> yaw_rate = smooth(heading, 1, w);
  const std::vector<double> ax = smooth(x, 2, kEgoAccelWindow), ay = smooth(y, 2, kEgoAccelWindow);
  std::vector<EgoState> log(n);
  for (int k = 0; k < n; ++k) {
    EgoState& e = log[k];
    e.time = s.TimeOf(k);
    e.pose = AdvanceAlongHeading(Pose2{sx[k], sy[k], WrapAngle(sh[k])}, -v.rear_axle_to_center());
    const Vec2 forward(std::cos(sh[k]), std::sin(sh[k]));
    e.vx = forward.dot(Vec2(vx[k], vy[k]));
    e.vy = Cross2(forward, Vec2(vx[k], vy[k]));
    e.ax = forward.dot(Vec2(ax[k], ay[k]));
    e.ay = Cross2(forward, Vec2(ax[k], ay[k]));
    e.yaw_rate = yaw_rate[k];
  }
  return log;
}

// The lanes the ego drove: map-matched poses, repeated lanes dropped, and gaps between lanes
// that are neither successor nor neighbour closed by a route search.
std::vector<int> DrivenRoute(const Map& map, const std::vector<EgoState>& log, int start,
                             double lane_change_cost_m) {
  std::vector<int> matched;
  for (size_t k = start; k < log.size(); ++k) {
    const int lane = LaneForPose(map, log[k].pose, 3.0);
    if (lane == -1 || (!matched.empty() && matched.back() == lane)) continue;
    if (std::find(matched.begin(), matched.end(), lane) != matched.end()) continue;
    matched.push_back(lane);
  }
  std::vector<int> route;
  for (int lane : matched) {
    if (route.empty()) {
      route.push_back(lane);
      continue;
    }
    const std::vector<int> link = FindRoute(map, route.back(), {lane}, lane_change_cost_m);
    if (link.empty()) continue;  // a matching glitch: skip the lane
    for (size_t i = 1; i < link.size(); ++i) {
      if (std::find(route.begin(), route.end(), link[i]) == route.end()) route.push_back(link[i]);
    }
  }
  return route;
}

// True when the track has a state at every step in [first, last].
std::string FormatMeters(double m) {
  std::ostringstream out;
  out << m << " m";
  return out.str();
}

bool Contiguous(const Track& track, long first, long last) {
  long count = 0;
  for (const TrackPoint& p : track.points) count += p.step >= first && p.step <= last;
  return count == last - first + 1;
}

std::string FileNumber(const std::string& csv_path) {
  const std::string stem = fs::path(csv_path).stem().string();
  const size_t underscore = stem.find_last_of('_');
  return underscore == std::string::npos ? stem : stem.substr(underscore + 1);
}

// One scene: `ego` drives frames [first_step, first_step + n).
Scenario MakeScene(const std::map<int, Track>& tracks, const Track& ego, long first_step, int n,
                   const Map& map, const std::string& id, const RecordingInfo& info,
                   const InteractionImportOptions& options, const RecordingSignals* signals) {
  Scenario s;
  s.id = id;
  s.type = info.location.empty() ? "interaction" : "interaction_" + info.location;
  s.tags = {"recorded", "interaction"};
  s.dt = 1.0 / info.frame_rate_hz;
  s.history_frames = options.history_frames;
  s.num_frames = n;
  s.map = map;
  if (signals != nullptr) s.map.traffic_lights = LightsForWindow(*signals, first_step, n);
  for (const auto& [track_id, track] : tracks) {
    if (track_id == ego.id) continue;
    Agent agent;
    agent.id = track_id;
    agent.type = track.type;
    agent.length = track.length;
    agent.width = track.width;
    agent.states = StatesInWindow(track, first_step, n);
    SmoothAgentStates(options.agent_smooth_frames, s.dt, &agent.states);
    if (std::any_of(agent.states.begin(), agent.states.end(),
                    [](const AgentState& st) { return st.valid; })) {
      s.agents.push_back(std::move(agent));
    }
  }
  s.ego_vehicle = EgoVehicle(ego);
  s.expert_log = EgoLog(StatesInWindow(ego, first_step, n), s.ego_vehicle, s);
  s.ego_initial = s.expert_log[s.start_frame()];
  s.route.lane_ids = DrivenRoute(map, s.expert_log, s.start_frame(), options.lane_change_cost_m);
  if (CountLaneChanges(map, s.route.lane_ids) > 0) {
    // The same roadblocks with fewer lane changes, when the lane graph allows it.
    const std::vector<int> direct =
        FindRoute(map, s.route.lane_ids.front(), RoadblockLanes(map, {s.route.lane_ids.back()}),
                  options.lane_change_cost_m);
    if (!direct.empty() &&
        CountLaneChanges(map, direct) < CountLaneChanges(map, s.route.lane_ids)) {
      s.route.lane_ids = direct;
    }
  }
  s.route.goal = s.expert_log.back().pose;
  return s;
}

}  // namespace

bool InteractionImportOptions::IsValid(std::string* error) const {
  if (history_frames < 0 || !(window_s > 0) || min_ego_future_s < 0 || min_ego_distance_m < 0 ||
      lane_change_cost_m < 0) {
    *error =
        "history_frames, min_ego_future_s, min_ego_distance_m and lane_change_cost_m must "
        "be >= 0, window_s > 0";
    return false;
  }
  if (agent_smooth_frames != 0 && (agent_smooth_frames < 5 || agent_smooth_frames % 2 == 0)) {
    *error =
        "agent_smooth_frames must be 0 or odd and >= 5, not " + std::to_string(agent_smooth_frames);
    return false;
  }
  return true;
}

std::vector<Scenario> ImportInteractionTracks(const std::string& csv_path, const Map& map,
                                              const RecordingInfo& info,
                                              const std::string& recording,
                                              const InteractionImportOptions& options,
                                              ImportReport* report,
                                              const RecordingSignals* signals) {
  auto skip = [report](const std::string& reason) {
    if (report != nullptr) ++report->windows_skipped[reason];
  };
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("interaction options: " + error);
  std::vector<std::string> warnings;
  const std::map<int, Track> tracks = ReadTracks(csv_path, info, &warnings);
  AddWarnings(warnings, report);
  const double dt = 1.0 / info.frame_rate_hz;
  const long window = std::lround(options.window_s / dt);
  const long min_future = std::lround(options.min_ego_future_s / dt);
  std::vector<Scenario> scenes;
  for (const auto& [id, track] : tracks) {
    if (!track.CanBeEgo()) continue;
    const long last = track.points.back().step;
    long start = track.points.front().step + options.history_frames;
    for (int w = 0; start + min_future <= last; ++w, start += window) {
      const long end = std::min(start + window, last);
      const long first = start - options.history_frames;
      if (!Contiguous(track, first, end)) {
        skip("ego track has a gap");
        break;
      }
      const Vec2 a = StatesInWindow(track, start, 1)[0].position();
      const Vec2 b = StatesInWindow(track, end, 1)[0].position();
      if ((b - a).norm() < options.min_ego_distance_m) {  // parked or waiting
        skip("ego moves < " + FormatMeters(options.min_ego_distance_m));
        continue;
      }
      const std::string scene_id = recording + "_" + FileNumber(csv_path) + "_ego" +
                                   std::to_string(id) + "_" + std::to_string(w);
      scenes.push_back(MakeScene(tracks, track, first, static_cast<int>(end - first + 1), map,
                                 scene_id, info, options, signals));
    }
  }
  return scenes;
}

std::vector<std::pair<std::string, RecordingInfo>> ReadRecordingMeta(const std::string& csv_path) {
  CsvReader csv(csv_path, ReadFileMaybeGzipped(csv_path));
  csv.Require({"id", "frameRate_hz", "originLat", "originLon"});
  std::vector<std::pair<std::string, RecordingInfo>> rows;
  while (csv.Next()) {
    RecordingInfo info;
    info.frame_rate_hz = csv.Number("frameRate_hz");
    if (!(info.frame_rate_hz > 0)) csv.Fail(csv.line(), "frameRate_hz must be positive");
    info.origin_lat = csv.Number("originLat");
    info.origin_lon = csv.Number("originLon");
    if (csv.Has("locationId")) info.location = csv.Text("locationId");
    if (csv.Has("speedLimit_kmh") && !csv.Text("speedLimit_kmh").empty()) {
      info.speed_limit_mps = csv.Number("speedLimit_kmh") / 3.6;
      if (info.speed_limit_mps < 0) csv.Fail(csv.line(), "speedLimit_kmh must be >= 0");
    }
    rows.push_back({csv.Text("id"), info});
  }
  return rows;
}

namespace {

// The meta-data row for a track file (vehicle_tracks_003.csv -> id "003"); defaults without it.
RecordingInfo InfoFor(const std::vector<std::pair<std::string, RecordingInfo>>& meta,
                      const std::string& csv_path) {
  const std::string number = FileNumber(csv_path);
  for (const auto& [id, info] : meta) {
    if (id == number) return info;
  }
  return meta.empty() ? RecordingInfo{} : meta.front().second;
}

std::vector<std::string> TrackFiles(const fs::path& folder) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    const bool csv = EndsWith(name, ".csv") || EndsWith(name, ".csv.gz");
    if (e.is_regular_file() && csv && name.find("_tracks_") != std::string::npos) {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The folder's MAP .kml (the first by name), or "" when it has none.
std::string SignalMapFile(const fs::path& folder) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    if (e.is_regular_file() && EndsWith(e.path().filename().string(), ".kml")) {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files.empty() ? "" : files.front();
}

// Lights for one track file: signal_phases_<number>.csv beside it, linked by the folder's .kml
// (phases without a .kml are a warning: no lights). `linked` caches the lights per map.
RecordingSignals SignalsFor(const fs::path& folder, const std::string& csv, const Map& map,
                            const RecordingInfo& info,
                            std::map<const Map*, std::vector<SignalLight>>* linked,
                            ImportReport* report) {
  RecordingSignals signals;
  const fs::path phases = folder / ("signal_phases_" + FileNumber(csv) + ".csv");
  if (!fs::exists(phases)) return signals;
  const std::string kml = SignalMapFile(folder);
  if (kml.empty()) {
    report->warnings.push_back(phases.string() + ": no .kml in " + folder.string() +
                               " links the signal groups to lanes; no traffic lights");
    return signals;
  }
  signals.phases = ReadSignalPhases(phases.string(), info.frame_rate_hz);
  if (!linked->count(&map)) {
    (*linked)[&map] = LinkSignals(ReadSignalMap(kml, info), map, kml, &report->warnings);
  }
  signals.lights = linked->at(&map);
  return signals;
}

// One recording folder: its map (per origin) and every track file.
void ImportRecording(const fs::path& folder, const fs::path& maps,
                     const InteractionImportOptions& options, ImportReport* report,
                     std::vector<Scenario>* out) {
  const std::string recording = folder.filename().string();
  std::vector<std::pair<std::string, RecordingInfo>> meta;
  try {
    if (fs::exists(folder / "meta_data.csv"))
      meta = ReadRecordingMeta((folder / "meta_data.csv").string());
  } catch (const ScenarioFormatError& e) {
    report->file_errors.push_back(e.what());
    return;
  }
  std::map<std::tuple<double, double, double>, Map> maps_by_origin;
  std::map<const Map*, std::vector<SignalLight>> linked;
  for (const std::string& csv : TrackFiles(folder)) {
    ++report->files_read;
    try {
      const RecordingInfo info = InfoFor(meta, csv);
      const auto key = std::make_tuple(info.origin_lat, info.origin_lon, info.speed_limit_mps);
      if (!maps_by_origin.count(key)) {
        maps_by_origin[key] = ReadLanelet2Map((maps / (recording + ".osm")).string(), info);
      }
      const Map& map = maps_by_origin[key];
      const RecordingSignals signals = SignalsFor(folder, csv, map, info, &linked, report);
      for (Scenario& s :
           ImportInteractionTracks(csv, map, info, recording, options, report, &signals)) {
        if (KeepImportedScenario(s, report)) out->push_back(std::move(s));
      }
    } catch (const ScenarioFormatError& e) {
      report->file_errors.push_back(e.what());
    }
  }
}

}  // namespace

std::vector<Scenario> ImportInteractionDataset(const std::string& folder,
                                               const InteractionImportOptions& options,
                                               ImportReport* report) {
  fs::path root(folder);
  auto is_dataset = [](const fs::path& p) {
    return fs::is_directory(p / "recorded_trackfiles") && fs::is_directory(p / "maps");
  };
  if (!is_dataset(root) && is_dataset(root / "datasets")) root /= "datasets";  // TAF-BW layout
  if (!is_dataset(root)) {
    throw ScenarioFormatError(folder + ": expected maps/ and recorded_trackfiles/ folders");
  }
  const fs::path tracks = root / "recorded_trackfiles";
  std::vector<fs::path> recordings;
  for (const fs::directory_entry& e : fs::directory_iterator(tracks)) {
    if (e.is_directory()) recordings.push_back(e.path());
  }
  std::sort(recordings.begin(), recordings.end());
  std::vector<Scenario> scenes;
  for (const fs::path& recording : recordings) {
    ImportRecording(recording, root / "maps", options, report, &scenes);
  }
  return scenes;
}

}  // namespace g2dp
