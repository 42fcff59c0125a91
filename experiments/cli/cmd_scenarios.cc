// `g2dp scenarios show | validate | render` (see cmd_scenarios.h).
#include "experiments/cli/cmd_scenarios.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "experiments/cli/commands.h"
#include "experiments/viz/render_scenario.h"
#include "scenarios/scenario_io.h"
#include "scenarios/validation.h"

namespace g2dp {
namespace {

std::string Fixed(double value, int digits = 2) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string MapSummary(const Map& map) {
  const long connectors = std::count_if(map.lanes.begin(), map.lanes.end(),
                                        [](const Lane& lane) { return lane.is_connector; });
  std::ostringstream out;
  out << map.lanes.size() << " lanes (" << connectors << " connectors), " << map.crosswalks.size()
      << " crosswalks, " << map.intersections.size() << " intersections, " << map.walkways.size()
      << " walkways, " << map.drivable_area.size() << " drivable polygons, "
      << map.traffic_lights.size() << " traffic lights";
  return out.str();
}

std::string AgentSummary(const Scenario& s) {
  std::map<std::string, int> by_type;
  int valid_at_start = 0;
  double max_speed = 0.0;
  for (const Agent& agent : s.agents) {
    ++by_type[AgentTypeToString(agent.type)];
    if (!agent.ValidAt(s.start_frame())) continue;
    ++valid_at_start;
    max_speed = std::max(max_speed, agent.states[s.start_frame()].speed());
  }
  std::vector<std::string> parts;
  for (const auto& [type, count] : by_type) parts.push_back(type + " " + std::to_string(count));
  return std::to_string(s.agents.size()) + " (" + Join(parts, ", ") + "); " +
         std::to_string(valid_at_start) + " present at the start, fastest " + Fixed(max_speed) +
         " m/s";
}

std::string ExpertSummary(const Scenario& s) {
  if (!s.has_expert_log()) return "none";
  double lo = 1e300, hi = 0.0, sum = 0.0, length = 0.0;
  for (size_t k = 0; k < s.expert_log.size(); ++k) {
    const double v = s.expert_log[k].speed();
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    sum += v;
    if (k > 0) {
      length += (s.expert_log[k].pose.position() - s.expert_log[k - 1].pose.position()).norm();
    }
  }
  return std::to_string(s.expert_log.size()) + " states, speed min/mean/max " + Fixed(lo) + " / " +
         Fixed(sum / s.expert_log.size()) + " / " + Fixed(hi) + " m/s, path " + Fixed(length, 1) +
         " m";
}

std::string RouteSummary(const Scenario& s) {
  double length = 0.0;
  std::vector<std::string> ids;
  for (int id : s.route.lane_ids) {
    ids.push_back(std::to_string(id));
    if (const Lane* lane = s.map.FindLane(id)) length += lane->centerline.length();
  }
  const Pose2& g = s.route.goal;
  return std::to_string(ids.size()) + " lanes [" + Join(ids, " ") + "], " + Fixed(length, 1) +
         " m; goal (" + Fixed(g.x) + ", " + Fixed(g.y) + ") heading " + Fixed(g.heading) + " rad" +
         (s.route.goal_region ? ", with goal region" : "");
}

// Prints the problems of one file; returns true when there are none.
bool ValidateOne(const std::string& file, std::ostream& out) {
  try {
    const std::vector<std::string> problems = ValidateScenario(ReadScenario(file));
    if (problems.empty()) {
      out << "ok    " << file << "\n";
      return true;
    }
    out << "FAIL  " << file << " (" << problems.size() << " problems)\n";
    for (const std::string& p : problems) out << "      - " << p << "\n";
  } catch (const ScenarioFormatError& e) {
    out << "FAIL  " << file << "\n      - " << e.what() << "\n";
  }
  return false;
}

}  // namespace

void ShowScenarioFile(const std::string& path, std::ostream& out) {
  const Scenario s = ReadScenario(path);
  const EgoState& ego = s.ego_initial;
  out << "file:        " << path << "\n"
      << "id:          " << s.id << "\n"
      << "type:        " << (s.type.empty() ? "(none)" : s.type) << "\n"
      << "tags:        " << (s.tags.empty() ? "(none)" : Join(s.tags, ", ")) << "\n"
      << "seed:        " << s.seed << "\n"
      << "frames:      " << s.num_frames << " (history " << s.history_frames << ", dt " << s.dt
      << " s, duration " << Fixed(s.duration(), 1) << " s after the start)\n"
      << "map:         " << MapSummary(s.map) << "\n"
      << "agents:      " << AgentSummary(s) << "\n"
      << "ego start:   (" << Fixed(ego.pose.x) << ", " << Fixed(ego.pose.y) << ") heading "
      << Fixed(ego.pose.heading) << " rad, speed " << Fixed(ego.speed()) << " m/s\n"
      << "expert log:  " << ExpertSummary(s) << "\n"
      << "route:       " << RouteSummary(s) << "\n";
}

int ValidateScenarioFiles(const std::string& path, std::ostream& out) {
  const std::vector<std::string> files = ListSuiteFiles(path);
  int bad = 0;
  for (const std::string& file : files) bad += ValidateOne(file, out) ? 0 : 1;
  out << files.size() - bad << " of " << files.size() << " files valid\n";
  return bad;
}

int RenderScenarioFiles(const std::string& path, const std::string& out_dir, int frame,
                        std::ostream& out) {
  RenderScenarioOptions options;
  options.frame = frame;
  int failed = 0;
  const std::vector<std::string> files = ListSuiteFiles(path);
  for (const std::string& file : files) {
    try {
      const Scenario s = ReadScenario(file);
      const std::string png = (std::filesystem::path(out_dir) / (s.id + ".png")).string();
      WriteScenarioPng(s, png, options);
      out << "wrote " << png << "\n";
    } catch (const std::exception& e) {  // format errors and unwritable PNGs alike
      out << "FAIL  " << file << ": " << e.what() << "\n";
      ++failed;
    }
  }
  out << files.size() - failed << " of " << files.size() << " scenarios rendered\n";
  return failed;
}

void AddScenariosCommands(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "scenarios", "Scenario files and suites");

  CLI::App* show = group->add_subcommand("show", "Summarise one scenario file");
  auto show_path = std::make_shared<std::string>();
  show->add_option("FILE", *show_path, "scenario file (.json or .json.gz)")->required();
  show->callback([show_path] { ShowScenarioFile(*show_path, std::cout); });

  CLI::App* validate = group->add_subcommand(
      "validate", "Check scenario files (format and semantics); exit code 1 if any has problems");
  auto validate_path = std::make_shared<std::string>();
  validate->add_option("PATH", *validate_path, "scenario file, suite folder or index file")
      ->required();
  validate->callback([validate_path] {
    if (ValidateScenarioFiles(*validate_path, std::cout) > 0) throw CLI::RuntimeError(1);
  });

  CLI::App* render = group->add_subcommand("render", "Bird's-eye PNG of each scenario");
  auto render_path = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>();
  auto frame = std::make_shared<int>(-1);
  render->add_option("PATH", *render_path, "scenario file, suite folder or index file")->required();
  render->add_option("--out", *out_dir, "folder for the PNGs (<id>.png)")->required();
  render->add_option("--frame", *frame, "frame to draw (-1 = the start frame)");
  render->callback([render_path, out_dir, frame] {
    if (RenderScenarioFiles(*render_path, *out_dir, *frame, std::cout) > 0) {
      throw CLI::RuntimeError(1);
    }
  });
  AddScenariosImportCommand(group);
}

}  // namespace g2dp
