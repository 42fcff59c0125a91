#include "diffusion/diffusion_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/rng.h"
#include "diffusion/network_denoiser.h"
#include "diffusion/plan_smoothing.h"

namespace g2dp {
namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

void HeadingsAlongPath(EgoCentricStates* states, const PathHeadingOptions& options, double dt) {
  const Eigen::Index last = states->rows() - 1;
  const double span = options.full_speed - options.min_speed;
  for (Eigen::Index k = 1; k <= last; ++k) {
    const Eigen::Index from = std::max<Eigen::Index>(k - options.stencil, 0);
    const Eigen::Index to = std::min<Eigen::Index>(k + options.stencil, last);
    const double dx = (*states)(to, 0) - (*states)(from, 0);
    const double dy = (*states)(to, 1) - (*states)(from, 1);
    const double chord = std::hypot(dx, dy);
    const double speed = chord / (static_cast<double>(to - from) * dt);
    const double w = std::clamp((speed - options.min_speed) / span, 0.0, 1.0);
    if (w == 0.0) continue;
    const double c = (1.0 - w) * (*states)(k, 2) + w * dx / chord;
    const double s = (1.0 - w) * (*states)(k, 3) + w * dy / chord;
    const double norm = std::hypot(c, s);
    if (norm == 0.0) continue;
    (*states)(k, 2) = c / norm;
    (*states)(k, 3) = s / norm;
  }
}

void HoldInsteadOfReversing(EgoCentricStates* states) {
  for (Eigen::Index k = 1; k < states->rows(); ++k) {
    const double along = ((*states)(k, 0) - (*states)(k - 1, 0)) * (*states)(k - 1, 2) +
                         ((*states)(k, 1) - (*states)(k - 1, 1)) * (*states)(k - 1, 3);
    if (along < 0.0) states->row(k) = states->row(k - 1);
  }
}

namespace {

// The quintic fade of AnchorStartSpeed: 1 at x = 0, 0 from x = 1 on, flat at both ends.
double Fade(double x) {
  if (x >= 1.0) return 0.0;
  return 1.0 - x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}

// The (x, y, cos, sin) row at arc length `sigma` of the polyline `path` with arc lengths `s`;
// past the end, along the last segment of non-zero length (or the last heading).
Eigen::RowVector4d AtArcLength(const EgoCentricStates& path, const std::vector<double>& s,
                               double sigma) {
  const Eigen::Index last = path.rows() - 1;
  if (sigma >= s[last]) {
    Eigen::Index j = last;
    while (j > 0 && s[j] - s[j - 1] <= 0.0) --j;
    Eigen::RowVector4d row = path.row(last);
    const double excess = sigma - s[last];
    if (j == 0) {
      row(0) += excess * path(last, 2);
      row(1) += excess * path(last, 3);
    } else {
      const double length = s[j] - s[j - 1];
      row(0) += excess * (path(j, 0) - path(j - 1, 0)) / length;
      row(1) += excess * (path(j, 1) - path(j - 1, 1)) / length;
    }
    return row;
  }
  const Eigen::Index j = std::upper_bound(s.begin(), s.end(), sigma) - s.begin();  // s[j] > sigma
  const double f = (sigma - s[j - 1]) / (s[j] - s[j - 1]);
  Eigen::RowVector4d row = (1.0 - f) * path.row(j - 1) + f * path.row(j);
  const double norm = std::hypot(row(2), row(3));
  if (norm > 0.0) row.tail<2>() /= norm;
  return row;
}

// s_0 = 0, s_k = s_{k-1} + |p_k - p_{k-1}|.
std::vector<double> ArcLengths(const EgoCentricStates& states) {
  std::vector<double> s(states.rows(), 0.0);
  for (Eigen::Index k = 1; k < states.rows(); ++k) {
    s[k] = s[k - 1] + std::hypot(states(k, 0) - states(k - 1, 0), states(k, 1) - states(k - 1, 1));
  }
  return s;
}

}  // namespace

void AnchorStartSpeed(EgoCentricStates* states, double ego_speed, int blend_poses, double dt) {
  const Eigen::Index n = states->rows();
  if (blend_poses < 1 || n < 2) return;
  const std::vector<double> s = ArcLengths(*states);
  const double offset = ego_speed - s[1] / dt;
  const EgoCentricStates path = *states;
  double sigma = 0.0;
  for (Eigen::Index k = 1; k < n; ++k) {
    const double v = (s[k] - s[k - 1]) / dt;
    sigma += dt * std::max(0.0, v + offset * Fade(static_cast<double>(k - 1) / blend_poses));
    states->row(k) = AtArcLength(path, s, sigma);
  }
}

void CapSpeedUp(EgoCentricStates* states, double ego_speed, double max_acceleration, double dt) {
  const Eigen::Index n = states->rows();
  if (!(max_acceleration > 0.0) || n < 2) return;
  const std::vector<double> s = ArcLengths(*states);
  const EgoCentricStates path = *states;
  double sigma = 0.0, speed = ego_speed;
  for (Eigen::Index k = 1; k < n; ++k) {
    speed = std::min((s[k] - s[k - 1]) / dt, std::max(speed, 0.0) + max_acceleration * dt);
    sigma += dt * speed;
    states->row(k) = AtArcLength(path, s, sigma);
  }
}

std::vector<double> WarmStartPrior(const Trajectory& previous, const Pose2& origin, double time,
                                   int num_poses, double dt) {
  std::vector<double> prior;
  const double end = previous.start_time + previous.duration();
  if (previous.size() < 2 || time < previous.start_time || time > end) return prior;
  const Pose2& last = previous.poses.back();
  const Pose2& before_last = previous.poses[previous.size() - 2];
  prior.reserve(static_cast<size_t>(num_poses) * 4);
  for (int k = 0; k < num_poses; ++k) {
    const double t = time + k * dt;
    Pose2 pose = previous.PoseAtTime(t);
    if (t > end) {
      const double u = (t - end) / previous.dt;
      pose = {last.x + u * (last.x - before_last.x), last.y + u * (last.y - before_last.y),
              last.heading};
    }
    const Pose2 local = ToLocal(origin, pose);
    const double state[4] = {local.x, local.y, std::cos(local.heading), std::sin(local.heading)};
    for (int c = 0; c < 4; ++c) {
      prior.push_back((state[c] - NormalisedState::kMean[c]) / NormalisedState::kStd[c]);
    }
  }
  return prior;
}

bool WarmStartOptions::IsValid(std::string* error) const {
  if (t >= 0.0 && t <= 1.0 && num_steps >= 0) return true;
  if (error) *error = "warm_start needs 0 <= t <= 1 and num_steps >= 0";
  return false;
}

bool PathHeadingOptions::IsValid(std::string* error) const {
  if (stencil >= 1 && min_speed >= 0 && full_speed > min_speed) return true;
  if (error) *error = "path_heading needs stencil >= 1 and 0 <= min_speed < full_speed";
  return false;
}

bool DiffusionPlannerOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (num_samples < 1) return fail("num_samples must be >= 1");
  if (select != "first" && select != "lowest_energy" && select != "medoid" &&
      select != "consistent") {
    return fail("select must be first, lowest_energy, medoid or consistent, got '" + select + "'");
  }
  if (!checkpoint.empty() && !torchscript.empty()) {
    return fail("name either checkpoint or torchscript, not both");
  }
  if (threads < 0) return fail("threads must be >= 0");
  if (anchor_speed_poses < 0) return fail("anchor_speed_poses must be >= 0");
  if (!(max_speed_up >= 0.0)) return fail("max_speed_up must be >= 0");
  if (!(plan_smoothing >= 0.0)) return fail("plan_smoothing must be >= 0");
  if (noise != "per_call" && noise != "per_scenario") {
    return fail("noise must be per_call or per_scenario, got '" + noise + "'");
  }
  if (warm_start.t > 0.0 && !(warm_start.t > sampler.t_end)) {
    return fail("warm_start.t must be above sampler.t_end");
  }
  if (heading != "model" && heading != "path") {
    return fail("heading must be model or path, got '" + heading + "'");
  }
  return warm_start.IsValid(error) && path_heading.IsValid(error) && sampler.IsValid(error) &&
         features.IsValid(error);
}

DiffusionPlanner::DiffusionPlanner(const DiffusionPlannerOptions& options,
                                   std::unique_ptr<SceneDenoiser> denoiser)
    : options_(options),
      denoiser_(std::move(denoiser)),
      features_(denoiser_->feature_options()),
      sampler_(options.sampler) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("DiffusionPlannerOptions: " + error);
  if (options_.threads > 0) torch::set_num_threads(options_.threads);
  if (options_.warm_start.t > 0.0) {
    DpmSolverOptions warm = options_.sampler;
    warm.t_start = options_.warm_start.t;
    if (options_.warm_start.num_steps > 0) warm.num_steps = options_.warm_start.num_steps;
    warm_sampler_ = std::make_unique<DpmSolverSampler>(warm);
  }
}

void DiffusionPlanner::PrepareRequest(const PlannerInput& input, SampleRequest* request) {
  request->num_samples = options_.num_samples;
  request->num_poses = features_.options().num_poses();
  const int noise_frame = options_.noise == "per_scenario" ? 0 : input.frame;
  request->seed = DeriveSeed(static_cast<std::uint64_t>(options_.seed), scenario_id_, noise_frame);
  request->prior = nullptr;
  if (warm_sampler_ == nullptr || previous_plan_.empty()) return;
  const std::vector<double> one =
      WarmStartPrior(previous_plan_, input.ego.pose, input.time, request->num_poses, 0.1);
  if (one.empty()) return;
  prior_.clear();
  for (int s = 0; s < request->num_samples; ++s)
    prior_.insert(prior_.end(), one.begin(), one.end());
  request->prior = &prior_;
}

std::unique_ptr<DiffusionPlanner> DiffusionPlanner::FromOptions(
    const DiffusionPlannerOptions& options) {
  std::unique_ptr<SceneDenoiser> denoiser;
  if (!options.checkpoint.empty()) {
    denoiser = std::make_unique<NetworkDenoiser>(LoadDenoiserCheckpoint(options.checkpoint));
  } else if (!options.torchscript.empty()) {
    denoiser = std::make_unique<TorchScriptDenoiser>(options.torchscript, options.features);
  } else {
    throw std::runtime_error("diffusion planner: set `checkpoint` or `torchscript`");
  }
  return std::make_unique<DiffusionPlanner>(options, std::move(denoiser));
}

Trajectory DiffusionPlanner::Plan(const PlannerInput& input, PlannerReport* report) {
  auto start = std::chrono::steady_clock::now();
  denoiser_->Condition(features_.Build(input));
  timings_.features_ms = MsSince(start);

  start = std::chrono::steady_clock::now();
  SampleRequest request;
  PrepareRequest(input, &request);
  SamplerHook* hook = hook_provider_ ? hook_provider_(input) : nullptr;
  if (trace_ != nullptr) trace_->entries.clear();
  DpmSolverSampler& sampler = request.prior != nullptr ? *warm_sampler_ : sampler_;
  sampler.Sample(*denoiser_, request, hook, &result_, trace_);
  if (hook != nullptr && options_.select == "lowest_energy" && options_.num_samples > 1) {
    ScoreFinalSamples(*hook, request, sampler.options().num_steps);
  }
  timings_.sampling_ms = MsSince(start);

  start = std::chrono::steady_clock::now();
  Trajectory plan;
  if (result_.finite) {
    selected_ = Select(input);
    plan = Candidate(selected_, input);
  } else {
    // A non-finite sample: hold the current pose rather than pass NaNs to the controller.
    selected_ = -1;
    plan.dt = 0.1;
    plan.start_time = input.time;
    plan.poses.assign(request.num_poses, input.ego.pose);
  }
  timings_.conversion_ms = MsSince(start);
  previous_plan_ = result_.finite ? plan : Trajectory{};
  if (report != nullptr) {
    std::ostringstream summary;
    summary << "diffusion: " << result_.summary << ", sample " << selected_ << "/"
            << options_.num_samples << (result_.finite ? "" : " (held the current pose)");
    report->summary = summary.str();
  }
  return plan;
}

Trajectory DiffusionPlanner::Candidate(int s, const PlannerInput& input) const {
  const int p_count = features_.options().num_poses();
  EgoCentricStates states(p_count, 4);
  const double* x = result_.x0.data() + static_cast<size_t>(s) * p_count * 4;
  for (int p = 0; p < p_count; ++p) {
    for (int c = 0; c < 4; ++c) {
      states(p, c) = x[p * 4 + c] * NormalisedState::kStd[c] + NormalisedState::kMean[c];
    }
  }
  SmoothPlanPoses(&states, options_.plan_smoothing);
  if (!options_.allow_reverse) HoldInsteadOfReversing(&states);
  AnchorStartSpeed(&states, input.ego.speed(), options_.anchor_speed_poses, 0.1);
  CapSpeedUp(&states, input.ego.speed(), options_.max_speed_up, 0.1);
  if (options_.heading == "path") HeadingsAlongPath(&states, options_.path_heading, 0.1);
  return Trajectory::FromEgoCentric(states, input.ego.pose, 0.1, input.time);
}

std::vector<Trajectory> DiffusionPlanner::LastCandidates(const PlannerInput& input) const {
  std::vector<Trajectory> candidates;
  const size_t per_sample = static_cast<size_t>(features_.options().num_poses()) * 4;
  if (!result_.finite || per_sample == 0) return candidates;
  const size_t count = result_.x0.size() / per_sample;
  for (size_t s = 0; s < count; ++s) candidates.push_back(Candidate(static_cast<int>(s), input));
  return candidates;
}

void DiffusionPlanner::ScoreFinalSamples(SamplerHook& hook, const SampleRequest& request,
                                         int num_steps) {
  SamplerStep step;
  step.step = step.num_steps = num_steps;
  step.t = 0.0;
  step.alpha = 1.0;
  step.sigma = 0.0;
  step.num_samples = request.num_samples;
  step.num_poses = request.num_poses;
  grad_scratch_.resize(result_.x0.size());
  std::vector<double> energies(request.num_samples);
  if (result_.finite &&
      hook.EnergyGradient(step, result_.x0.data(), grad_scratch_.data(), energies.data())) {
    result_.energies = std::move(energies);
  }
}

int DiffusionPlanner::Select(const PlannerInput& input) const {
  const int count = options_.num_samples;
  if (count == 1 || options_.select == "first") return 0;
  if (options_.select == "consistent" && !previous_plan_.empty()) {
    return ClosestToPrevious(input);
  }
  if (options_.select == "lowest_energy") {
    if (result_.energies.size() != static_cast<size_t>(count)) return 0;
    int best = 0;
    for (int s = 1; s < count; ++s) {
      if (result_.energies[s] < result_.energies[best]) best = s;
    }
    return best;
  }
  const size_t n = result_.x0.size() / count;
  int best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int a = 0; a < count; ++a) {
    double cost = 0.0;
    for (int b = 0; b < count; ++b) {
      for (size_t i = 0; i < n; ++i) {
        const double d = result_.x0[a * n + i] - result_.x0[b * n + i];
        cost += d * d;
      }
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = a;
    }
  }
  return best;
}

double DistanceToPlan(const Trajectory& candidate, const Trajectory& previous) {
  const double end = previous.start_time + previous.duration();
  double sum = 0.0;
  int count = 0;
  for (int k = 1; k < candidate.size(); ++k) {
    const double t = candidate.start_time + static_cast<double>(k) * candidate.dt;
    if (t < previous.start_time || t > end) continue;
    const Pose2 a = candidate.poses[k], b = previous.PoseAtTime(t);
    sum += std::hypot(a.x - b.x, a.y - b.y);
    ++count;
  }
  return count == 0 ? 0.0 : sum / count;
}

int DiffusionPlanner::ClosestToPrevious(const PlannerInput& input) const {
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int s = 0; s < options_.num_samples; ++s) {
    const double distance = DistanceToPlan(Candidate(s, input), previous_plan_);
    if (distance < best_distance) {
      best_distance = distance;
      best = s;
    }
  }
  return best;
}

std::unique_ptr<Planner> MakeDiffusionPlanner(const ConfigNode& config) {
  return DiffusionPlanner::FromOptions(ReadOptions<DiffusionPlannerOptions>(config));
}

void RegisterDiffusionPlanners(Registry<Planner, const ConfigNode&>& registry) {
  registry.Register("diffusion", "DPM-Solver++ diffusion planner (unguided unless a hook is set)",
                    MakeDiffusionPlanner);
}

}  // namespace g2dp
