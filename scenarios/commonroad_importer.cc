// CommonRoad XML -> scenarios: file, obstacles, planning problems (see commonroad_importer.h).
#include "scenarios/commonroad_importer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "scenarios/commonroad_importer_xml.h"
#include "scenarios/importer_common.h"
#include "scenarios/scenario_io.h"

namespace g2dp {

namespace {

using commonroad_internal::Child;
using commonroad_internal::ExactOrMid;
using commonroad_internal::Fail;
using commonroad_internal::Number;
using commonroad_internal::XmlFile;

const char* const kTopLevel[] = {
    "location",       "scenarioTags",        "lanelet",         "trafficSign",
    "trafficLight",   "intersection",        "obstacle",        "dynamicObstacle",
    "staticObstacle", "environmentObstacle", "phantomObstacle", "planningProblem"};

void LoadFile(const std::string& path, XmlFile* file) {
  file->path = path;
  file->text = ReadFileMaybeGzipped(path);
  const pugi::xml_parse_result result =
      file->doc.load_buffer(file->text.data(), file->text.size(), pugi::parse_default);
  if (!result) {
    throw ScenarioFormatError(path + ":" + std::to_string(LineOfOffset(file->text, result.offset)) +
                              ": malformed XML: " + result.description());
  }
  const pugi::xml_node root = file->doc.child("commonRoad");
  if (!root) throw ScenarioFormatError(path + ": not a CommonRoad file (no <commonRoad> root)");
  file->version = root.attribute("commonRoadVersion").value();
  if (file->version != "2018b" && file->version != "2020a") {
    Fail(*file, root,
         "has unsupported commonRoadVersion '" + file->version +
             "' (this importer reads 2018b and 2020a)");
  }
  const double dt = root.attribute("timeStepSize").as_double(-1.0);
  if (std::abs(dt - 0.1) > 1e-9) {
    Fail(*file, root,
         "has timeStepSize '" + std::string(root.attribute("timeStepSize").value()) +
             "'; only 0.1 s (10 Hz) is supported");
  }
  for (pugi::xml_node child : root.children()) {
    if (child.type() != pugi::node_element) continue;
    if (std::find_if(std::begin(kTopLevel), std::end(kTopLevel), [&](const char* name) {
          return std::string(name) == child.name();
        }) == std::end(kTopLevel)) {
      Fail(*file, child, "is an unknown element");
    }
  }
}

// CommonRoad's obstacle types (2018b and 2020a). An unknown type is kept as a vehicle (the
// conservative type) with a warning naming file, line, element and type.
AgentType ObstacleType(const XmlFile& file, const pugi::xml_node& obstacle,
                       std::vector<std::string>* warnings) {
  const pugi::xml_node node = Child(file, obstacle, "type");
  const std::string type = node.child_value();
  for (const char* v : {"car", "truck", "bus", "motorcycle", "taxi", "priorityVehicle", "train"}) {
    if (type == v) return AgentType::kVehicle;
  }
  if (type == "bicycle") return AgentType::kBicycle;
  if (type == "pedestrian") return AgentType::kPedestrian;
  for (const char* s : {"parkedVehicle", "constructionZone", "roadBoundary", "building", "pillar",
                        "median_strip", "unknown"}) {
    if (type == s) return AgentType::kStaticObject;
  }
  warnings->push_back(commonroad_internal::Locate(file, obstacle) + " unknown obstacle type '" +
                      type + "', kept as a vehicle");
  return AgentType::kVehicle;
}

// Box size from <shape>: rectangle, circle (square of the diameter) or polygon (bounding box).
void ShapeSize(const XmlFile& file, const pugi::xml_node& obstacle, Agent* agent) {
  const pugi::xml_node shape = Child(file, obstacle, "shape");
  if (pugi::xml_node rect = shape.child("rectangle")) {
    agent->length = Number(file, Child(file, rect, "length"));
    agent->width = Number(file, Child(file, rect, "width"));
  } else if (pugi::xml_node circle = shape.child("circle")) {
    agent->length = agent->width = 2.0 * Number(file, Child(file, circle, "radius"));
  } else if (pugi::xml_node polygon = shape.child("polygon")) {
    const std::vector<Vec2> pts = commonroad_internal::Points(file, polygon);
    if (pts.size() < 3) Fail(file, polygon, "needs at least 3 points");
    Vec2 lo = pts[0], hi = pts[0];
    for (const Vec2& p : pts) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    agent->length = hi.x() - lo.x();
    agent->width = hi.y() - lo.y();
  } else {
    Fail(file, shape, "has no rectangle, circle or polygon");
  }
  if (!(agent->length > 0.0 && agent->width > 0.0)) Fail(file, shape, "has a non-positive size");
}

struct RawState {
  int step = 0;
  AgentState state;
  bool has_velocity = false;
};

RawState ReadState(const XmlFile& file, const pugi::xml_node& node) {
  RawState raw;
  raw.step = static_cast<int>(std::lround(ExactOrMid(file, Child(file, node, "time"))));
  const pugi::xml_node position = Child(file, node, "position");
  const Vec2 p = commonroad_internal::Point(file, Child(file, position, "point"));
  raw.state.x = p.x();
  raw.state.y = p.y();
  raw.state.heading = ExactOrMid(file, Child(file, node, "orientation"));
  if (pugi::xml_node v = node.child("velocity")) {
    const double speed = ExactOrMid(file, v);
    raw.state.vx = speed * std::cos(raw.state.heading);
    raw.state.vy = speed * std::sin(raw.state.heading);
    raw.has_velocity = true;
  }
  raw.state.valid = true;
  return raw;
}

// An obstacle's recorded states (initial state + trajectory), ordered by time step.
std::vector<RawState> ObstacleStates(const XmlFile& file, const pugi::xml_node& obstacle) {
  std::vector<RawState> states = {ReadState(file, Child(file, obstacle, "initialState"))};
  for (pugi::xml_node s : obstacle.child("trajectory").children("state")) {
    states.push_back(ReadState(file, s));
    if (states.back().step <= states[states.size() - 2].step) {
      Fail(file, s, "has a time step that does not increase");
    }
  }
  return states;
}

struct Obstacle {
  Agent agent;
  std::vector<RawState> states;
  bool is_static = false;
};

std::vector<Obstacle> ReadObstacles(const XmlFile& file, std::vector<std::string>* warnings) {
  std::vector<Obstacle> out;
  for (pugi::xml_node node : file.doc.child("commonRoad").children()) {
    const std::string tag = node.name();
    if (tag != "obstacle" && tag != "dynamicObstacle" && tag != "staticObstacle") continue;
    Obstacle o;
    o.agent.id = commonroad_internal::IntAttribute(file, node, "id");
    o.agent.type = ObstacleType(file, node, warnings);
    ShapeSize(file, node, &o.agent);
    o.is_static = tag == "staticObstacle" ||
                  (tag == "obstacle" && std::string(node.child_value("role")) == "static");
    o.states = ObstacleStates(file, node);
    out.push_back(std::move(o));
  }
  return out;
}

// Fills agent->states for frames 0..num_frames-1 (frame = step + step_to_frame); velocities
// missing in the file are central differences of the positions.
void PlaceStates(const Obstacle& o, int num_frames, int step_to_frame, double dt, Agent* agent) {
  agent->states.assign(num_frames, AgentState{});
  for (const RawState& raw : o.states) {
    const int frame = raw.step + step_to_frame;
    if (o.is_static) {
      for (AgentState& s : agent->states) s = raw.state;
      return;
    }
    if (frame >= 0 && frame < num_frames) agent->states[frame] = raw.state;
  }
  for (size_t i = 0; i < o.states.size(); ++i) {
    const int frame = o.states[i].step + step_to_frame;
    if (o.states[i].has_velocity || frame < 0 || frame >= num_frames || o.states.size() < 2) {
      continue;
    }
    const RawState& a = o.states[i > 0 ? i - 1 : 0];
    const RawState& b = o.states[std::min(i + 1, o.states.size() - 1)];
    const double t = (b.step - a.step) * dt;
    agent->states[frame].vx = (b.state.x - a.state.x) / t;
    agent->states[frame].vy = (b.state.y - a.state.y) / t;
  }
}

std::vector<std::string> ScenarioTags(const XmlFile& file) {
  std::vector<std::string> tags = {"recorded", "commonroad"};
  const pugi::xml_node root = file.doc.child("commonRoad");
  std::string attr = root.attribute("tags").value();
  size_t start = 0;
  while (start < attr.size()) {
    const size_t end = std::min(attr.find(' ', start), attr.size());
    if (end > start) tags.push_back(attr.substr(start, end - start));
    start = end + 1;
  }
  for (pugi::xml_node tag : root.child("scenarioTags").children()) tags.push_back(tag.name());
  return tags;
}

// What a planning problem's goal states say: lanelets to reach, an optional region and pose.
struct Goal {
  std::set<int> lanelets;
  std::optional<Polygon> region;
  std::optional<Pose2> pose;
  std::vector<std::string> tags;  // "goal_time_s=a..b", "goal_speed_mps=a..b"
};

// "<name>=<start>..<end>" of an interval element (or an exact value); times are converted from
// time steps to seconds after the start step.
std::string IntervalTag(const XmlFile& file, const pugi::xml_node& node, const char* name,
                        double scale, double offset) {
  double lo = 0.0, hi = 0.0;
  if (pugi::xml_node exact = node.child("exact")) {
    lo = hi = Number(file, exact);
  } else {
    lo = Number(file, Child(file, node, "intervalStart"));
    hi = Number(file, Child(file, node, "intervalEnd"));
  }
  if (hi < lo) Fail(file, node, "has intervalEnd < intervalStart");
  std::ostringstream out;
  out << name << "=" << (lo - offset) * scale << ".." << (hi - offset) * scale;
  return out.str();
}

// The goal shape as a polygon, with its centre and orientation.
void ReadGoalShape(const XmlFile& file, const pugi::xml_node& position, Goal* goal) {
  for (pugi::xml_node ref : position.children("lanelet")) {
    goal->lanelets.insert(commonroad_internal::IntAttribute(file, ref, "ref"));
  }
  if (pugi::xml_node rect = position.child("rectangle")) {
    const double heading =
        rect.child("orientation") ? Number(file, rect.child("orientation")) : 0.0;
    const Vec2 center = commonroad_internal::Point(file, Child(file, rect, "center"));
    const OrientedBox box{center, heading, Number(file, Child(file, rect, "length")),
                          Number(file, Child(file, rect, "width"))};
    goal->region = box.AsPolygon();
    goal->pose = Pose2{center.x(), center.y(), heading};
  } else if (pugi::xml_node circle = position.child("circle")) {
    const Vec2 c = commonroad_internal::Point(file, Child(file, circle, "center"));
    const double r = Number(file, Child(file, circle, "radius"));
    Polygon ring;
    for (int i = 0; i < 16; ++i)
      ring.push_back(c + r * Vec2(std::cos(i * kPi / 8), std::sin(i * kPi / 8)));
    goal->region = ring;
    goal->pose = Pose2{c.x(), c.y(), 0.0};
  } else if (pugi::xml_node polygon = position.child("polygon")) {
    goal->region = commonroad_internal::Points(file, polygon);
    Vec2 mean = Vec2::Zero();
    for (const Vec2& p : *goal->region) mean += p;
    mean /= static_cast<double>(goal->region->size());
    goal->pose = Pose2{mean.x(), mean.y(), 0.0};
  }
}

Goal ReadGoal(const XmlFile& file, const pugi::xml_node& problem, const Map& map, int start_step,
              double dt) {
  Goal goal;
  for (pugi::xml_node state : problem.children("goalState")) {
    if (pugi::xml_node position = state.child("position")) ReadGoalShape(file, position, &goal);
    if (pugi::xml_node time = state.child("time")) {
      goal.tags.push_back(IntervalTag(file, time, "goal_time_s", dt, start_step));
    }
    if (pugi::xml_node velocity = state.child("velocity")) {
      goal.tags.push_back(IntervalTag(file, velocity, "goal_speed_mps", 1.0, 0.0));
    }
    if (goal.pose && state.child("orientation") && !state.child("position").child("rectangle")) {
      goal.pose->heading = ExactOrMid(file, state.child("orientation"));
    }
  }
  if (goal.pose && goal.lanelets.empty()) {
    const int lane = LaneForPose(map, *goal.pose);
    if (lane != -1) goal.lanelets.insert(lane);
  }
  return goal;
}

// The route from the start lanelet to the goal (or straight ahead), the goal pose and region.
void PlanRoute(const Map& map, const Pose2& start, const Goal& goal,
               const CommonRoadImportOptions& options, Route* route) {
  const int start_lane = LaneForPose(map, start);
  if (start_lane == -1) return;  // the scenario is then filtered ("route is empty")
  // Any lane of a goal lanelet's roadblock is a goal: the route then changes lanes only where
  // the lane graph forces it (progress is measured on roadblocks anyway).
  const std::set<int> goals = RoadblockLanes(map, goal.lanelets);
  route->lane_ids = FindRoute(map, start_lane, goals, options.lane_change_cost_m);
  if (route->lane_ids.empty()) route->lane_ids = FollowLanes(map, start_lane, 300.0);
  const Lane* last = map.FindLane(route->lane_ids.back());
  const bool reached = goals.count(last->id) > 0;
  if (goal.pose) {
    route->goal = *goal.pose;
  } else {
    const double s = reached ? 0.5 * last->centerline.length() : last->centerline.length();
    route->goal = last->centerline.PoseAt(s);
  }
  if (goal.region) {
    route->goal_region = goal.region;
  } else if (reached) {
    route->goal_region = last->AsPolygon();
  }
}

EgoState ReadEgoStart(const XmlFile& file, const pugi::xml_node& problem,
                      const VehicleParameters& vehicle, int* start_step) {
  const pugi::xml_node initial = Child(file, problem, "initialState");
  const RawState raw = ReadState(file, initial);
  *start_step = raw.step;
  EgoState ego;
  // The position is the box centre of the recorded car the ego replaces: move to the rear axle.
  ego.pose = AdvanceAlongHeading(Pose2{raw.state.x, raw.state.y, raw.state.heading},
                                 -vehicle.rear_axle_to_center());
  ego.vx = std::hypot(raw.state.vx, raw.state.vy);
  if (pugi::xml_node yaw = initial.child("yawRate")) ego.yaw_rate = ExactOrMid(file, yaw);
  if (pugi::xml_node slip = initial.child("slipAngle"))
    ego.vy = ego.vx * std::tan(ExactOrMid(file, slip));
  return ego;
}

std::string LocationOf(const std::string& benchmark_id) {
  return benchmark_id.substr(0, benchmark_id.find('-'));
}

}  // namespace

int FillUnknownSpeedLimits(double speed_limit_mps, Map* map) {
  if (speed_limit_mps <= 0.0) return 0;
  int filled = 0;
  for (Lane& lane : map->lanes) {
    if (lane.speed_limit > 0.0) continue;
    lane.speed_limit = speed_limit_mps;
    ++filled;
  }
  return filled;
}

std::vector<Scenario> ImportCommonRoadFile(const std::string& path,
                                           const CommonRoadImportOptions& options,
                                           ImportReport* report) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("CommonRoad import options: " + error);
  XmlFile file;
  LoadFile(path, &file);
  const pugi::xml_node root = file.doc.child("commonRoad");
  const std::string benchmark = root.attribute("benchmarkID").value();
  if (benchmark.empty()) Fail(file, root, "has no benchmarkID");
  std::vector<std::string> warnings;
  const std::vector<Obstacle> obstacles = ReadObstacles(file, &warnings);
  AddWarnings(warnings, report);
  std::vector<pugi::xml_node> problems(root.children("planningProblem").begin(),
                                       root.children("planningProblem").end());
  if (problems.empty()) Fail(file, root, "has no planningProblem");
  std::vector<Scenario> scenarios;
  bool warned_limits = false;  // one speed-limit warning per file, not per planning problem
  for (const pugi::xml_node& problem : problems) {
    Scenario s;
    s.id = benchmark +
           (problems.size() > 1 ? "_pp" + std::string(problem.attribute("id").value()) : "");
    s.type = "commonroad_" + LocationOf(benchmark);
    s.tags = ScenarioTags(file);
    s.history_frames = options.history_frames;
    int start_step = 0;
    s.ego_initial = ReadEgoStart(file, problem, s.ego_vehicle, &start_step);
    int last_step = start_step;
    for (const Obstacle& o : obstacles) last_step = std::max(last_step, o.states.back().step);
    const int future = std::min<int>(std::lround(options.window_s / s.dt), last_step - start_step);
    if (future * s.dt < options.min_future_s - 1e-9) {
      if (report == nullptr) {
        Fail(file, problem,
             "leaves only " + std::to_string(future * s.dt) + " s of recorded traffic");
      }
      std::ostringstream reason;
      reason << "recorded traffic < " << options.min_future_s << " s after the start";
      ++report->windows_skipped[reason.str()];
      continue;
    }
    s.num_frames = s.history_frames + 1 + future;
    const int step_to_frame = s.history_frames - start_step;
    s.map = commonroad_internal::ReadCommonRoadMap(file, s.num_frames, step_to_frame);
    const int filled = FillUnknownSpeedLimits(options.unknown_speed_limit_kmh / 3.6, &s.map);
    if (filled > 0 && report != nullptr && !warned_limits) {
      warned_limits = true;
      std::ostringstream warning;
      warning << path << ": " << filled << " of " << s.map.lanes.size()
              << " lanelets have no speed limit; given " << options.unknown_speed_limit_kmh
              << " km/h (unknown_speed_limit_kmh)";
      report->warnings.push_back(warning.str());
    }
    for (const Obstacle& o : obstacles) {
      Agent agent = o.agent;
      PlaceStates(o, s.num_frames, step_to_frame, s.dt, &agent);
      if (std::any_of(agent.states.begin(), agent.states.end(),
                      [](const AgentState& st) { return st.valid; })) {
        s.agents.push_back(std::move(agent));
      }
    }
    const Goal goal = ReadGoal(file, problem, s.map, start_step, s.dt);
    s.tags.insert(s.tags.end(), goal.tags.begin(), goal.tags.end());
    PlanRoute(s.map, AdvanceAlongHeading(s.ego_initial.pose, s.ego_vehicle.rear_axle_to_center()),
              goal, options, &s.route);
    scenarios.push_back(std::move(s));
  }
  return scenarios;
}

std::vector<Scenario> ImportCommonRoadDataset(const std::string& folder_or_file,
                                              const CommonRoadImportOptions& options,
                                              ImportReport* report) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  if (fs::is_directory(folder_or_file)) {
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(folder_or_file)) {
      const std::string name = e.path().filename().string();
      const bool xml = (name.size() > 4 && name.compare(name.size() - 4, 4, ".xml") == 0) ||
                       (name.size() > 7 && name.compare(name.size() - 7, 7, ".xml.gz") == 0);
      if (e.is_regular_file() && xml) files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(folder_or_file);
  }
  std::vector<Scenario> scenes;
  for (const std::string& file : files) {
    ++report->files_read;
    try {
      for (Scenario& s : ImportCommonRoadFile(file, options, report)) {
        if (KeepImportedScenario(s, report)) scenes.push_back(std::move(s));
      }
    } catch (const ScenarioFormatError& e) {
      report->file_errors.push_back(e.what());
    }
  }
  return scenes;
}

bool CommonRoadImportOptions::IsValid(std::string* error) const {
  if (history_frames < 0 || !(window_s > 0) || lane_change_cost_m < 0 || min_future_s < 0) {
    *error = "history_frames and lane_change_cost_m must be >= 0, window_s > 0";
    return false;
  }
  if (!(unknown_speed_limit_kmh >= 0.0 && unknown_speed_limit_kmh <= 200.0)) {
    *error = "unknown_speed_limit_kmh must lie in [0, 200] km/h, not " +
             std::to_string(unknown_speed_limit_kmh);
    return false;
  }
  return true;
}

}  // namespace g2dp
