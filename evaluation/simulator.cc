// Closed-loop simulation (see simulator.h).
#include "evaluation/simulator.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace g2dp {
namespace {

int Iterations(const Scenario& scenario, double duration) {
  const int available = scenario.num_frames - scenario.start_frame();
  const int wanted = static_cast<int>(std::floor(duration / scenario.dt + 1e-9)) + 1;
  return std::max(0, std::min(available, wanted));
}

AgentState ToAgentState(const TrackedObject& o) {
  AgentState s;
  s.x = o.box.center.x();
  s.y = o.box.center.y();
  s.heading = o.box.heading;
  s.vx = o.velocity.x();
  s.vy = o.velocity.y();
  s.valid = true;
  return s;
}

// Builds the planner's view at `frame` from the recorded steps (this run) and the log (earlier).
class InputBuilder {
 public:
  InputBuilder(const Scenario& scenario, const Route& route,
               const std::vector<SimulationStep>& steps, int history)
      : scenario_(scenario), route_(route), steps_(steps), history_(history) {}

  void Build(int frame, const EgoState& ego, const std::vector<TrackedObject>& objects,
             PlannerInput* input) const {
    const int start = scenario_.start_frame();
    input->frame = frame;
    input->time = scenario_.TimeOf(frame);
    input->ego = ego;
    input->ego_history.clear();
    for (int g = frame - history_ + 1; g <= frame; ++g) {
      if (g == frame) {
        input->ego_history.push_back(ego);
      } else if (g >= start) {
        input->ego_history.push_back(steps_[g - start].ego);
      } else if (g >= 0 && g < static_cast<int>(scenario_.expert_log.size())) {
        input->ego_history.push_back(scenario_.expert_log[g]);
      } else {
        EgoState pad =
            input->ego_history.empty() ? scenario_.ego_initial : input->ego_history.back();
        pad.time = scenario_.TimeOf(g);
        input->ego_history.push_back(pad);
      }
    }
    input->agents.clear();
    for (const TrackedObject& o : objects) {
      ObservedAgent agent;
      agent.id = o.id;
      agent.type = o.type;
      agent.length = o.box.length;
      agent.width = o.box.width;
      const g2dp::Agent* logged = scenario_.FindAgent(o.id);
      for (int g = frame - history_ + 1; g <= frame; ++g) {
        AgentState s;  // invalid unless found
        if (g == frame) {
          s = ToAgentState(o);
        } else if (g >= start) {
          for (const TrackedObject& p : steps_[g - start].objects) {
            if (p.id == o.id) s = ToAgentState(p);
          }
        } else if (logged && logged->ValidAt(g)) {
          s = logged->states[g];
        }
        agent.history.push_back(s);
      }
      input->agents.push_back(std::move(agent));
    }
    input->map = &scenario_.map;
    input->route = &route_;
    input->vehicle = &scenario_.ego_vehicle;
    input->scenario = &scenario_;
  }

 private:
  const Scenario& scenario_;
  const Route& route_;  // the route the planner is shown
  const std::vector<SimulationStep>& steps_;
  int history_;
};

void CheckPlan(const Trajectory& plan, const Planner& planner, int frame) {
  bool ok = plan.size() >= 2 && plan.dt > 0.0 && std::isfinite(plan.start_time);
  for (const Pose2& p : plan.poses) {
    ok = ok && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading);
  }
  if (!ok) {
    throw std::runtime_error("planner '" + std::string(planner.name()) +
                             "' returned an unusable trajectory at frame " + std::to_string(frame) +
                             " (" + std::to_string(plan.size()) + " poses, dt " +
                             std::to_string(plan.dt) + ")");
  }
}

}  // namespace

EgoState InitialEgoState(const Scenario& scenario, const std::string& initial_state) {
  EgoState ego = scenario.ego_initial;
  ego.time = 0.0;
  if (initial_state == "log") return ego;
  if (initial_state != "nuplan") {
    throw std::invalid_argument("initial_state must be nuplan or log, not '" + initial_state + "'");
  }
  ego.steering_angle = 0.0;
  ego.steering_rate = 0.0;
  ego.yaw_rate = 0.0;
  ego.yaw_acceleration = 0.0;
  return ego;
}

bool SimulatorOptions::IsValid(std::string* error) const {
  if (!(duration > 0.0) || history_samples < 1) {
    if (error) *error = "duration must be positive and history_samples >= 1";
    return false;
  }
  if (initial_state != "nuplan" && initial_state != "log") {
    if (error) *error = "initial_state must be nuplan or log, not '" + initial_state + "'";
    return false;
  }
  if (!(route_continuation >= 0.0) || !std::isfinite(route_continuation)) {
    if (error)
      *error = "route_continuation must be >= 0 m, not " + std::to_string(route_continuation);
    return false;
  }
  return controller.tracker.IsValid(error) && controller.bicycle.IsValid(error) &&
         idm.IsValid(error) && metrics.IsValid(error);
}

Simulator::Simulator(const SimulatorOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("simulator options: " + error);
}

SimulationLog Simulator::Run(const Scenario& scenario, Planner& planner,
                             SimulationMode mode) const {
  SimulationLog log;
  log.scenario_id = scenario.id;
  log.scenario_type = scenario.type;
  log.planner = std::string(planner.name());
  log.mode = mode;
  const int iterations = Iterations(scenario, options_.duration);
  if (iterations < 2) return log;
  const int start = scenario.start_frame();
  const MapIndex map(scenario.map);
  TwoStageController controller(scenario.ego_vehicle, options_.controller);
  EgoState ego = InitialEgoState(scenario, options_.initial_state);
  std::unique_ptr<IdmAgents> idm;
  if (mode == SimulationMode::kReactive) {
    idm = std::make_unique<IdmAgents>(scenario, map, options_.idm, ego);
  }
  planner.Reset(scenario);
  log.steps.reserve(iterations - 1);
  const Route planner_route =
      ContinuedRoute(scenario.map, scenario.route, options_.route_continuation);
  InputBuilder builder(scenario, planner_route, log.steps, options_.history_samples);
  PlannerInput input;
  for (int i = 0; i + 1 < iterations; ++i) {
    const int frame = start + i;
    SimulationStep step;
    step.frame = frame;
    step.ego = ego;
    if (idm) {
      idm->AppendObjects(&step.objects);
      AppendOpenLoopObjects(scenario, frame, &step.objects);
    } else {
      AppendLogObjects(scenario, frame, &step.objects);
    }
    builder.Build(frame, ego, step.objects, &input);
    PlannerReport report;
    const auto t0 = std::chrono::steady_clock::now();
    step.plan = planner.Plan(input, &report);
    step.planner_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    step.planner_summary = report.summary;
    CheckPlan(step.plan, planner, frame);
    if (i + 2 < iterations) {  // the last iteration is not propagated
      const double next_time = scenario.TimeOf(frame + 1);
      const EgoState current = ego;
      ego = controller.Step(current, step.plan, next_time);
      if (idm) idm->Propagate(current, frame + 1, next_time - current.time);
    }
    log.steps.push_back(std::move(step));
  }
  return log;
}

std::vector<Vec2> RouteReferenceCenters(const Scenario& scenario, double spacing) {
  std::vector<const Lane*> lanes;
  for (int id : scenario.route.lane_ids) {
    const Lane* lane = scenario.map.FindLane(id);
    if (lane == nullptr || lane->centerline.empty()) {
      throw std::invalid_argument("scenario " + scenario.id + ": route lane " + std::to_string(id) +
                                  " is not in the map or has no centreline");
    }
    lanes.push_back(lane);
  }
  std::vector<Vec2> centers;
  if (lanes.empty()) return centers;
  const Vec2 start = scenario.ego_vehicle.BoxAt(scenario.ego_initial.pose).center;
  const Vec2 goal = scenario.ego_vehicle.BoxAt(scenario.route.goal).center;
  const double s_start = lanes.front()->centerline.Project(start).arc_length;
  const double s_goal = lanes.back()->centerline.Project(goal).arc_length;
  centers.push_back(start);
  for (size_t i = 0; i < lanes.size(); ++i) {
    const Polyline& line = lanes[i]->centerline;
    const double s0 = i == 0 ? s_start : 0.0;
    const double s1 = i + 1 == lanes.size() ? s_goal : line.length();
    for (double s = s0 + spacing; s < s1; s += spacing) centers.push_back(line.PointAt(s));
    if (s1 > s0) centers.push_back(line.PointAt(s1));
  }
  return centers;
}

std::vector<Vec2> ExpertCenters(const Scenario& scenario, int iterations) {
  std::vector<Vec2> centers;
  if (!scenario.has_expert_log()) return RouteReferenceCenters(scenario);
  const int start = scenario.start_frame();
  for (int i = 0; i < iterations && start + i < static_cast<int>(scenario.expert_log.size()); ++i) {
    centers.push_back(scenario.ego_vehicle.BoxAt(scenario.expert_log[start + i].pose).center);
  }
  return centers;
}

MetricScores EvaluateLog(const Scenario& scenario, const MapIndex& map, const SimulationLog& log,
                         const MetricOptions& options, CollisionResult* collisions) {
  MetricInput in;
  in.map = &map;
  in.vehicle = scenario.ego_vehicle;
  in.ego = log.EgoStates();
  in.objects = log.Objects();
  const ExpertRoute expert =
      BuildExpertRoute(map, ExpertCenters(scenario, static_cast<int>(log.steps.size()) + 1));
  return EvaluateMetrics(in, expert, options, collisions);
}

SimulationResult Simulator::RunAndEvaluate(const Scenario& scenario, Planner& planner,
                                           SimulationMode mode) const {
  SimulationResult result;
  result.log = Run(scenario, planner, mode);
  const MapIndex map(scenario.map);
  result.scores = EvaluateLog(scenario, map, result.log, options_.metrics, &result.collisions);
  return result;
}

}  // namespace g2dp
