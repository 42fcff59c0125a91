// INTERACTION-style CSV tracks -> scenes with one recorded car as the ego (see
// interaction_importer.h).
#include "scenarios/interaction_importer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

#include "core/savitzky_golay.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

struct TrackPoint {
  long step = 0;  // timestamp / frame period
  AgentState state;
};

struct Track {
  int id = 0;
  AgentType type = AgentType::kVehicle;
  double length = 4.0;
  double width = 2.0;
  std::vector<TrackPoint> points;  // ordered by step
};

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

double Cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) {
    if (!field.empty() && field.back() == '\r') field.pop_back();
    fields.push_back(field);
  }
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// A CSV file read by header: Number/Text of a named column on the current line.
class CsvReader {
 public:
  CsvReader(std::string path, const std::string& text) : path_(std::move(path)), in_(text) {
    std::string header;
    if (!std::getline(in_, header)) Fail(1, "is empty");
    const std::vector<std::string> names = SplitCsv(header);
    for (size_t i = 0; i < names.size(); ++i) {
      // A repeated name would leave fewer columns than header fields, and a row of that many
      // fields would pass the count check yet miss the later index (found by the fuzzer).
      if (!columns_.emplace(names[i], static_cast<int>(i)).second) {
        Fail(1, "names column '" + names[i] + "' twice");
      }
    }
  }
  bool Has(const std::string& column) const { return columns_.count(column) > 0; }
  void Require(const std::vector<std::string>& columns) const {
    for (const std::string& c : columns) {
      if (!Has(c)) Fail(1, "has no column '" + c + "'");
    }
  }
  bool Next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (line.find_first_not_of(" \r") == std::string::npos) continue;
      fields_ = SplitCsv(line);
      if (fields_.size() != columns_.size()) {
        Fail(line_, "has " + std::to_string(fields_.size()) + " fields, the header " +
                        std::to_string(columns_.size()));
      }
      return true;
    }
    return false;
  }
  const std::string& Text(const std::string& column) const { return fields_[columns_.at(column)]; }
  double Number(const std::string& column) const {
    const std::string& text = Text(column);
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value)) {
      Fail(line_, "column '" + column + "': not a finite number '" + text + "'");
    }
    return value;
  }
  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw ScenarioFormatError(path_ + ":" + std::to_string(line) + ": " + what);
  }
  int line() const { return line_; }

 private:
  std::string path_;
  std::istringstream in_;
  std::map<std::string, int> columns_;
  std::vector<std::string> fields_;
  int line_ = 1;
};

AgentType ParseType(const CsvReader& csv, const std::string& name) {
  std::string t = name;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "car" || t == "truck" || t == "bus" || t == "motorcycle" || t == "van") {
    return AgentType::kVehicle;
  }
  if (t == "pedestrian") return AgentType::kPedestrian;
  if (t == "bicycle" || t == "pedestrian/bicycle") {
    return t == "bicycle" ? AgentType::kBicycle : AgentType::kPedestrian;
  }
  csv.Fail(csv.line(), "unknown agent_type '" + name + "'");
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

std::map<int, Track> ReadTracks(const std::string& path, const RecordingInfo& info) {
  CsvReader csv(path, ReadFileMaybeGzipped(path));
  csv.Require({"track_id", "frame_id", "timestamp_ms", "agent_type", "x", "y", "vx", "vy"});
  const double period_ms = 1000.0 / info.frame_rate_hz;
  std::map<int, Track> tracks;
  while (csv.Next()) {
    const int id = static_cast<int>(csv.Number("track_id"));
    Track& track = tracks[id];
    track.id = id;
    track.type = ParseType(csv, csv.Text("agent_type"));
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
    const bool pedestrian = track.type == AgentType::kPedestrian;
    track.length = csv.Has("length") && !csv.Text("length").empty() ? csv.Number("length")
                                                                    : (pedestrian ? 0.6 : 4.0);
    track.width = csv.Has("width") && !csv.Text("width").empty() ? csv.Number("width")
                                                                 : (pedestrian ? 0.6 : 2.0);
    if (!(track.length > 0 && track.width > 0)) csv.Fail(csv.line(), "non-positive box size");
    track.points.push_back(p);
  }
  for (auto& [id, track] : tracks) RepairDirections(period_ms / 1000.0, &track);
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

// Ego states from box states: positions and unwrapped headings smoothed by a Savitzky-Golay
// filter (kEgoSmoothWindow samples, cubic), velocities / accelerations / yaw rate its first and
// second derivatives, rotated into the body frame; the pose moved to the rear axle.
std::vector<EgoState> EgoLog(const std::vector<AgentState>& states, const VehicleParameters& v,
                             const Scenario& s) {
  constexpr int kEgoSmoothWindow = 11;  // 1 s at 10 Hz
  const int n = static_cast<int>(states.size());
  const int window = std::min(kEgoSmoothWindow, n % 2 == 1 ? n : n - 1);
  std::vector<double> x(n), y(n), heading(n);
  for (int k = 0; k < n; ++k) {
    x[k] = states[k].x;
    y[k] = states[k].y;
    heading[k] = states[k].heading;
  }
  heading = UnwrapAngles(heading);
  auto smooth = [&](const std::vector<double>& f, int deriv) {
    return window >= 5 ? SavitzkyGolayFilter(f, window, 3, deriv, s.dt)
                       : (deriv == 0 ? f : std::vector<double>(n, 0.0));
  };
  const std::vector<double> sx = smooth(x, 0), sy = smooth(y, 0), sh = smooth(heading, 0);
  const std::vector<double> vx = smooth(x, 1), vy = smooth(y, 1), yaw_rate = smooth(heading, 1);
  const std::vector<double> ax = smooth(x, 2), ay = smooth(y, 2);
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
                   const InteractionImportOptions& options) {
  Scenario s;
  s.id = id;
  s.type = info.location.empty() ? "interaction" : "interaction_" + info.location;
  s.tags = {"recorded", "interaction"};
  s.dt = 1.0 / info.frame_rate_hz;
  s.history_frames = options.history_frames;
  s.num_frames = n;
  s.map = map;
  for (const auto& [track_id, track] : tracks) {
    if (track_id == ego.id) continue;
    Agent agent;
    agent.id = track_id;
    agent.type = track.type;
    agent.length = track.length;
    agent.width = track.width;
    agent.states = StatesInWindow(track, first_step, n);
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
  return true;
}

std::vector<Scenario> ImportInteractionTracks(const std::string& csv_path, const Map& map,
                                              const RecordingInfo& info,
                                              const std::string& recording,
                                              const InteractionImportOptions& options,
                                              ImportReport* report) {
  auto skip = [report](const std::string& reason) {
    if (report != nullptr) ++report->windows_skipped[reason];
  };
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("interaction options: " + error);
  const std::map<int, Track> tracks = ReadTracks(csv_path, info);
  const double dt = 1.0 / info.frame_rate_hz;
  const long window = std::lround(options.window_s / dt);
  const long min_future = std::lround(options.min_ego_future_s / dt);
  std::vector<Scenario> scenes;
  for (const auto& [id, track] : tracks) {
    if (track.type != AgentType::kVehicle) continue;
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
                                 scene_id, info, options));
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
  for (const std::string& csv : TrackFiles(folder)) {
    ++report->files_read;
    try {
      const RecordingInfo info = InfoFor(meta, csv);
      const auto key = std::make_tuple(info.origin_lat, info.origin_lon, info.speed_limit_mps);
      if (!maps_by_origin.count(key)) {
        maps_by_origin[key] = ReadLanelet2Map((maps / (recording + ".osm")).string(), info);
      }
      for (Scenario& s :
           ImportInteractionTracks(csv, maps_by_origin[key], info, recording, options, report)) {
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
