// SimulationLog JSON round trip and (gzipped) files (see simulation_log.h).
#include "evaluation/simulation_log.h"

#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace g2dp {
namespace {

using nlohmann::json;

bool IsGz(const std::string& path) {
  return path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
}

json EgoToJson(const EgoState& e) {
  return json::array({e.time, e.pose.x, e.pose.y, e.pose.heading, e.vx, e.vy, e.ax, e.ay,
                      e.yaw_rate, e.yaw_acceleration, e.steering_angle, e.steering_rate});
}

EgoState EgoFromJson(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 12) throw SimulationLogError(where + ": ego must be 12 numbers");
  EgoState e;
  double* fields[] = {
      &e.time, &e.pose.x,   &e.pose.y,           &e.pose.heading,   &e.vx,           &e.vy, &e.ax,
      &e.ay,   &e.yaw_rate, &e.yaw_acceleration, &e.steering_angle, &e.steering_rate};
  for (int k = 0; k < 12; ++k) *fields[k] = j[k].get<double>();
  return e;
}

json ObjectToJson(const TrackedObject& o) {
  return json::array({o.id, AgentTypeToString(o.type), o.box.center.x(), o.box.center.y(),
                      o.box.heading, o.box.length, o.box.width, o.velocity.x(), o.velocity.y()});
}

TrackedObject ObjectFromJson(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 9)
    throw SimulationLogError(where + ": object must have 9 fields");
  TrackedObject o;
  o.id = j[0].get<int>();
  o.type = StringToAgentType(j[1].get<std::string>());
  o.box.center = Vec2(j[2].get<double>(), j[3].get<double>());
  o.box.heading = j[4].get<double>();
  o.box.length = j[5].get<double>();
  o.box.width = j[6].get<double>();
  o.velocity = Vec2(j[7].get<double>(), j[8].get<double>());
  return o;
}

}  // namespace

const char* SimulationModeToString(SimulationMode mode) {
  return mode == SimulationMode::kReactive ? "r" : "nr";
}

SimulationMode StringToSimulationMode(const std::string& name) {
  if (name == "nr" || name == "non_reactive") return SimulationMode::kNonReactive;
  if (name == "r" || name == "reactive") return SimulationMode::kReactive;
  throw std::invalid_argument("unknown simulation mode '" + name + "'; known: nr, r");
}

std::vector<EgoState> SimulationLog::EgoStates() const {
  std::vector<EgoState> out;
  out.reserve(steps.size());
  for (const SimulationStep& s : steps) out.push_back(s.ego);
  return out;
}

std::vector<std::vector<TrackedObject>> SimulationLog::Objects() const {
  std::vector<std::vector<TrackedObject>> out;
  out.reserve(steps.size());
  for (const SimulationStep& s : steps) out.push_back(s.objects);
  return out;
}

double SimulationLog::MeanPlannerSeconds() const {
  if (steps.empty()) return 0.0;
  double sum = 0.0;
  for (const SimulationStep& s : steps) sum += s.planner_seconds;
  return sum / steps.size();
}

json SimulationLogToJson(const SimulationLog& log) {
  json steps = json::array();
  for (const SimulationStep& s : log.steps) {
    json objects = json::array();
    for (const TrackedObject& o : s.objects) objects.push_back(ObjectToJson(o));
    json poses = json::array();
    for (const Pose2& p : s.plan.poses) poses.push_back(json::array({p.x, p.y, p.heading}));
    steps.push_back(
        {{"frame", s.frame},
         {"ego", EgoToJson(s.ego)},
         {"objects", objects},
         {"plan", {{"dt", s.plan.dt}, {"start_time", s.plan.start_time}, {"poses", poses}}},
         {"planner_seconds", s.planner_seconds},
         {"planner_summary", s.planner_summary}});
  }
  return {{"format", "g2dp_simulation_log"},
          {"version", SimulationLog::kFormatVersion},
          {"scenario_id", log.scenario_id},
          {"scenario_type", log.scenario_type},
          {"planner", log.planner},
          {"mode", SimulationModeToString(log.mode)},
          {"steps", steps}};
}

SimulationLog SimulationLogFromJson(const json& j, const std::string& source) {
  SimulationLog log;
  try {
    if (j.value("format", "") != "g2dp_simulation_log") {
      throw SimulationLogError(source + ": field 'format' is not 'g2dp_simulation_log'");
    }
    if (j.at("version").get<int>() != SimulationLog::kFormatVersion) {
      throw SimulationLogError(source + ": unsupported version " + j.at("version").dump());
    }
    log.scenario_id = j.at("scenario_id").get<std::string>();
    log.scenario_type = j.at("scenario_type").get<std::string>();
    log.planner = j.at("planner").get<std::string>();
    log.mode = StringToSimulationMode(j.at("mode").get<std::string>());
    const json& steps = j.at("steps");
    for (size_t i = 0; i < steps.size(); ++i) {
      const std::string where = source + ": steps/" + std::to_string(i);
      const json& s = steps[i];
      SimulationStep step;
      step.frame = s.at("frame").get<int>();
      step.ego = EgoFromJson(s.at("ego"), where + "/ego");
      for (const json& o : s.at("objects")) step.objects.push_back(ObjectFromJson(o, where));
      step.plan.dt = s.at("plan").at("dt").get<double>();
      step.plan.start_time = s.at("plan").at("start_time").get<double>();
      for (const json& p : s.at("plan").at("poses")) {
        step.plan.poses.push_back(
            {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()});
      }
      step.planner_seconds = s.at("planner_seconds").get<double>();
      step.planner_summary = s.value("planner_summary", "");
      log.steps.push_back(std::move(step));
    }
  } catch (const json::exception& e) {
    throw SimulationLogError(source + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw SimulationLogError(source + ": " + e.what());
  }
  return log;
}

void WriteSimulationLog(const SimulationLog& log, const std::string& path) {
  const std::string text = SimulationLogToJson(log).dump();
  const std::string tmp = path + ".tmp";
  if (IsGz(path)) {
    gzFile f = gzopen(tmp.c_str(), "wb");
    if (!f) throw SimulationLogError("cannot write " + tmp);
    const int written = gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
    if (written != static_cast<int>(text.size())) throw SimulationLogError("short write " + tmp);
  } else {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw SimulationLogError("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw SimulationLogError("cannot rename to " + path);
}

SimulationLog ReadSimulationLog(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");  // reads plain files transparently
  if (!f) throw SimulationLogError("cannot open simulation log " + path);
  std::string text;
  char buffer[1 << 16];
  int n = 0;
  while ((n = gzread(f, buffer, sizeof(buffer))) > 0) text.append(buffer, n);
  gzclose(f);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw SimulationLogError(path + ": not valid JSON: " + e.what());
  }
  return SimulationLogFromJson(j, path);
}

}  // namespace g2dp
