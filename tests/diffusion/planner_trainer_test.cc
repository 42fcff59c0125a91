#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "diffusion/denoiser_trainer.h"
#include "diffusion/diffusion_planner.h"
#include "diffusion/network_denoiser.h"
#include "scenarios/scenario_generator.h"

namespace g2dp {
namespace {

// Two short simulated scenarios (one generator attempt each, deterministic from the seed).
const std::vector<Scenario>& Scenarios() {
  static const std::vector<Scenario> scenarios = [] {
    GeneratorOptions options;
    options.duration = 5.0;
    std::vector<Scenario> out;
    out.push_back(SimulateScenario(options, "high_magnitude_speed", "diff_a", 11).scenario);
    out.push_back(SimulateScenario(options, "stopping_with_lead", "diff_b", 12).scenario);
    return out;
  }();
  return scenarios;
}

DenoiserNetOptions TinyNet() {
  DenoiserNetOptions options;
  options.hidden(32).heads(2).encoder_layers(1).decoder_layers(1);
  return options;
}

TEST(ExpertSamplesTest, InputAndTargetComeFromTheLog) {
  const Scenario& s = Scenarios()[0];
  const std::vector<int> frames = SampleFrames(s, 30);
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.front(), s.start_frame());
  EXPECT_EQ(frames.back() + 30, static_cast<int>(s.expert_log.size()) - 1);
  PlannerInput input;
  ExpertInputAt(s, frames[5], 21, &input);
  EXPECT_EQ(input.ego.pose.x, s.expert_log[frames[5]].pose.x);
  EXPECT_EQ(input.ego_history.size(), 21u);
  for (const ObservedAgent& a : input.agents) {
    ASSERT_EQ(a.history.size(), 21u);
    EXPECT_TRUE(a.current().valid);
  }
  const Trajectory target = ExpertFuture(s, frames[5], 30);
  EXPECT_EQ(target.size(), 31);
  EXPECT_EQ(target.poses[30].x, s.expert_log[frames[5] + 30].pose.x);

  // Perturbation moves pose 0 with the ego and fades out by blend_poses.
  AugmentationOptions aug;
  aug.probability = 1.0;
  aug.min_speed = 0.0;
  Rng rng(5);
  Trajectory perturbed = target;
  ASSERT_TRUE(PerturbSample(aug, rng, &input, &perturbed));
  EXPECT_NEAR(perturbed.poses[0].x, input.ego.pose.x, 1e-12);
  EXPECT_NEAR(perturbed.poses[0].heading, input.ego.pose.heading, 1e-12);
  const double shift = std::hypot(perturbed.poses[0].x - target.poses[0].x,
                                  perturbed.poses[0].y - target.poses[0].y);
  EXPECT_LE(shift, aug.max_lateral + 1e-12);
  EXPECT_EQ(perturbed.poses[25].x, target.poses[25].x);
}

TEST(DiffusionPlannerTest, PlansFromTheCurrentPoseDeterministically) {
  const Scenario& s = Scenarios()[0];
  DiffusionPlannerOptions options;
  options.num_samples = 4;
  options.select = "medoid";
  DenoiserNet net(TinyNet());
  DiffusionPlanner planner(options, std::make_unique<NetworkDenoiser>(net));
  planner.Reset(s);
  PlannerInput input;
  ExpertInputAt(s, s.start_frame() + 3, 21, &input);
  PlannerReport report;
  const Trajectory a = planner.Plan(input, &report);
  ASSERT_EQ(a.size(), 31);
  EXPECT_NEAR(a.poses[0].x, input.ego.pose.x, 1e-9);
  EXPECT_NEAR(a.poses[0].y, input.ego.pose.y, 1e-9);
  EXPECT_DOUBLE_EQ(a.dt, 0.1);
  EXPECT_DOUBLE_EQ(a.start_time, input.time);
  EXPECT_EQ(planner.last_result().network_evaluations, 11);
  EXPECT_NE(report.summary.find("11 NFE"), std::string::npos);
  // The untrained network's output layer is zero: x0 = 0 normalised, i.e. 10 m ahead.
  const Vec2 local = ToLocal(input.ego.pose, a.poses[15].position());
  EXPECT_NEAR(local.x(), 10.0, 1e-4);
  EXPECT_NEAR(local.y(), 0.0, 1e-4);
  const Trajectory b = planner.Plan(input);
  EXPECT_EQ(planner.last_result().x0.size(), 4u * 31 * 4);
  EXPECT_EQ(a.poses.back().x, b.poses.back().x);
}

// A planner with random weights, so that samples depend on the noise.
std::unique_ptr<DiffusionPlanner> RandomPlanner(const DiffusionPlannerOptions& options) {
  DenoiserNet net(TinyNet());
  torch::manual_seed(3);
  {
    torch::NoGradGuard no_grad;
    for (torch::Tensor& p : net->parameters()) p.normal_(0.0, 0.2);
  }
  return std::make_unique<DiffusionPlanner>(options, std::make_unique<NetworkDenoiser>(net));
}

// Never corrects; the energy of a sample is minus the normalised y of its last pose.
class PreferLeftHook : public SamplerHook {
 public:
  std::string_view name() const override { return "prefer_left"; }
  bool ActiveAt(const SamplerStep&) const override { return false; }
  double Scale(const SamplerStep&) const override { return 0.0; }
  InjectionForm injection() const override { return InjectionForm::kX0StraightThrough; }
  int inner_steps() const override { return 1; }
  bool EnergyGradient(const SamplerStep& step, const double* x0, double* grad,
                      double* energies) override {
    const int per = step.num_poses * 4;
    std::fill(grad, grad + step.num_samples * per, 0.0);
    for (int s = 0; s < step.num_samples; ++s) energies[s] = -x0[s * per + per - 3];
    return true;
  }
};

// lowest_energy scores the final samples with the hook's energy, also when it never corrects
// (selection by the energy instead of gradient steps), and picks the lowest.
TEST(DiffusionPlannerTest, LowestEnergySelectsByTheFinalSamplesEnergy) {
  const Scenario& s = Scenarios()[0];
  DiffusionPlannerOptions options;
  options.num_samples = 6;
  options.select = "lowest_energy";
  std::unique_ptr<DiffusionPlanner> random = RandomPlanner(options);  // samples that differ
  DiffusionPlanner& planner = *random;
  PreferLeftHook hook;
  planner.SetHookProvider([&hook](const PlannerInput&) { return &hook; });
  planner.Reset(s);
  PlannerInput input;
  ExpertInputAt(s, s.start_frame() + 3, 21, &input);
  planner.Plan(input);
  const std::vector<double>& x0 = planner.last_result().x0;
  const int per = 31 * 4;
  int best = 0;
  for (int k = 1; k < 6; ++k) {
    if (x0[k * per + per - 3] > x0[best * per + per - 3]) best = k;
  }
  EXPECT_NE(best, 0) << "the seed should not make the first sample the leftmost";
  EXPECT_EQ(planner.last_selected(), best);
  ASSERT_EQ(planner.last_result().energies.size(), 6u);
  EXPECT_DOUBLE_EQ(planner.last_result().energies[best], -x0[best * per + per - 3]);
}

// consistent: a scenario's first call takes the medoid; a later call the sample closest to the
// previous plan (DistanceToPlan); Reset forgets the plan.
TEST(DiffusionPlannerTest, ConsistentSelectsTheSampleClosestToThePreviousPlan) {
  const Scenario& s = Scenarios()[0];
  DiffusionPlannerOptions options;
  options.num_samples = 6;
  options.select = "medoid";
  PlannerInput input;
  ExpertInputAt(s, s.start_frame() + 3, 21, &input);
  auto medoid = RandomPlanner(options);
  medoid->Reset(s);
  medoid->Plan(input);
  options.select = "consistent";
  auto planner = RandomPlanner(options);
  planner->Reset(s);
  const Trajectory first = planner->Plan(input);
  EXPECT_EQ(planner->last_selected(), medoid->last_selected());
  ExpertInputAt(s, s.start_frame() + 4, 21, &input);
  planner->Plan(input);
  const std::vector<Trajectory> candidates = planner->LastCandidates(input);
  ASSERT_EQ(candidates.size(), 6u);
  int closest = 0;
  for (int k = 1; k < 6; ++k) {
    if (DistanceToPlan(candidates[k], first) < DistanceToPlan(candidates[closest], first)) {
      closest = k;
    }
  }
  EXPECT_NE(closest, 0) << "the seed should not make the first sample the closest";
  EXPECT_EQ(planner->last_selected(), closest);
}

TEST(DistanceToPlanTest, MeanOffsetOverTheCommonTimes) {
  Trajectory previous, candidate;
  previous.start_time = 0.0;
  candidate.start_time = 1.0;
  for (int k = 0; k <= 30; ++k) {
    previous.poses.push_back({1.0 * k, 0.0, 0.0});
    candidate.poses.push_back({10.0 + 1.0 * k, 2.0, 0.0});  // 2 m to the left of previous
  }
  EXPECT_NEAR(DistanceToPlan(candidate, previous), 2.0, 1e-9);  // poses 1..20 overlap
  candidate.start_time = 3.5;
  EXPECT_EQ(DistanceToPlan(candidate, previous), 0.0);  // no common time
}

TEST(DiffusionPlannerTest, ConfigErrorsNameTheField) {
  DiffusionPlannerOptions options;
  options.select = "best";
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("select"), std::string::npos);
  EXPECT_THROW(MakeDiffusionPlanner(ConfigNode::FromString("num_sample: 2")), ConfigError);
  EXPECT_THROW(MakeDiffusionPlanner(ConfigNode::FromString("num_samples: 2")), std::runtime_error);
}

// per_scenario: one noise draw for every call of a scenario, so the same input at another frame
// gives the same plan; per_call draws anew.
TEST(DiffusionPlannerTest, SharedNoiseRepeatsThePlanAcrossFrames) {
  const Scenario& s = Scenarios()[0];
  PlannerInput input;
  ExpertInputAt(s, s.start_frame() + 3, 21, &input);
  auto plan_at_frames = [&](const std::string& noise) {
    DiffusionPlannerOptions options;
    options.noise = noise;
    auto planner = RandomPlanner(options);
    planner->Reset(s);
    const Trajectory a = planner->Plan(input);
    input.frame += 1;
    const Trajectory b = planner->Plan(input);
    input.frame -= 1;
    return std::make_pair(a.poses.back(), b.poses.back());
  };
  const auto [shared_a, shared_b] = plan_at_frames("per_scenario");
  EXPECT_EQ(shared_a.x, shared_b.x);
  EXPECT_EQ(shared_a.y, shared_b.y);
  const auto [fresh_a, fresh_b] = plan_at_frames("per_call");
  EXPECT_GT(std::hypot(fresh_a.x - fresh_b.x, fresh_a.y - fresh_b.y), 1e-3);
}

// warm_start: the first call of a scenario solves from noise (11 evaluations), the next ones from
// the previous plan at t with warm_start.num_steps steps; Reset forgets the plan.
TEST(DiffusionPlannerTest, WarmStartSolvesFromThePreviousPlanAfterTheFirstCall) {
  const Scenario& s = Scenarios()[0];
  DiffusionPlannerOptions options;
  options.warm_start.t = 0.4;
  options.warm_start.num_steps = 4;
  auto planner = RandomPlanner(options);
  planner->Reset(s);
  PlannerInput input;
  ExpertInputAt(s, s.start_frame() + 3, 21, &input);
  planner->Plan(input);
  EXPECT_EQ(planner->last_result().network_evaluations, 11);
  ExpertInputAt(s, s.start_frame() + 4, 21, &input);
  planner->Plan(input);
  EXPECT_EQ(planner->last_result().network_evaluations, 5);
  planner->Reset(s);
  planner->Plan(input);
  EXPECT_EQ(planner->last_result().network_evaluations, 11);

  options.warm_start.t = 1.5;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("warm_start"), std::string::npos) << error;
  options.warm_start.t = 0.0;
  options.noise = "shared";
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("noise must be per_call or per_scenario, got 'shared'"), std::string::npos);
}

// The prior holds the previous plan's poses at the new call's times in the new ego frame,
// normalised, extrapolated at the last step's velocity past the plan's end.
TEST(WarmStartPriorTest, ShiftsThePreviousPlanIntoTheCurrentFrame) {
  Trajectory previous;  // 10 m/s along +y from (5, 0), heading +y, poses 0 .. 30 from t = 2 s
  previous.start_time = 2.0;
  for (int k = 0; k <= 30; ++k) previous.poses.push_back({5.0, 1.0 * k, M_PI / 2});
  const Pose2 origin{5.0, 1.0, M_PI / 2};  // the ego 0.1 s later, on the plan
  const std::vector<double> prior = WarmStartPrior(previous, origin, 2.1, 31, 0.1);
  ASSERT_EQ(prior.size(), 31u * 4);
  for (int k = 0; k < 31; ++k) {  // local x = 1 m per pose ahead, including the extrapolated one
    const double expected[4] = {1.0 * k, 0.0, 1.0, 0.0};
    for (int c = 0; c < 4; ++c) {
      const double state = prior[k * 4 + c] * NormalisedState::kStd[c] + NormalisedState::kMean[c];
      EXPECT_NEAR(state, expected[c], 1e-9) << "pose " << k << " channel " << c;
    }
  }
  EXPECT_TRUE(WarmStartPrior(previous, origin, 1.9, 31, 0.1).empty());
  EXPECT_TRUE(WarmStartPrior(previous, origin, 5.1, 31, 0.1).empty());
}

DenoiserTrainerOptions TinyTraining(const std::string& dir) {
  DenoiserTrainerOptions options;
  options.model = TinyNet();
  options.output_dir = dir;
  options.epochs = 2;
  options.batch_size = 16;
  options.frame_stride = 4;
  options.max_val_samples = 4;
  options.learning_rate = 3e-3;
  options.warmup_steps = 0;
  options.threads = 1;
  options.log_every = 1000;
  return options;
}

// Poses on a circle of radius 50 m driven at `speed`, with every sampled heading set to 0.
EgoCentricStates ArcWithZeroHeadings(double speed) {
  EgoCentricStates states(31, 4);
  for (int k = 0; k < 31; ++k) {
    const double a = speed * 0.1 * k / 50.0;
    states.row(k) << 50.0 * std::sin(a), 50.0 - 50.0 * std::cos(a), 1.0, 0.0;
  }
  return states;
}

TEST(HeadingsAlongPathTest, FastPosesTakeThePathTangent) {
  EgoCentricStates states = ArcWithZeroHeadings(10.0);
  HeadingsAlongPath(&states, PathHeadingOptions{}, 0.1);
  EXPECT_EQ(states(0, 2), 1.0);  // pose 0 is the current pose
  EXPECT_EQ(states(0, 3), 0.0);
  for (int k = 1; k < 31; ++k) {
    const double tangent = 10.0 * 0.1 * k / 50.0;
    // A central chord over +-2 poses is the tangent exactly on a circle; the one-sided chords at
    // both ends lag or lead by half their arc angle (<= 2 poses x 0.02 rad).
    const double tolerance = (k >= 2 && k <= 28) ? 1e-9 : 0.021;
    EXPECT_NEAR(std::atan2(states(k, 3), states(k, 2)), tangent, tolerance) << "pose " << k;
    EXPECT_NEAR(std::hypot(states(k, 2), states(k, 3)), 1.0, 1e-12);
  }
}

TEST(HeadingsAlongPathTest, SlowPosesKeepTheSampledHeadingAndMidSpeedsBlend) {
  EgoCentricStates slow = ArcWithZeroHeadings(4.5);  // below min_speed = 5 m/s
  const EgoCentricStates sampled = slow;
  HeadingsAlongPath(&slow, PathHeadingOptions{}, 0.1);
  EXPECT_EQ(slow, sampled);

  EgoCentricStates mid = ArcWithZeroHeadings(6.5);  // halfway between 5 and 8 m/s
  HeadingsAlongPath(&mid, PathHeadingOptions{}, 0.1);
  for (int k = 5; k <= 25; k += 10) {
    const double tangent = 6.5 * 0.1 * k / 50.0;
    const double heading = std::atan2(mid(k, 3), mid(k, 2));
    EXPECT_GT(heading, 0.0);
    EXPECT_LT(heading, tangent);
    // Chord speed is 6.5 cos(chord angle / 2) ~ 6.5: w ~ 1/2, the bisector of 0 and the tangent.
    EXPECT_NEAR(heading, 0.5 * tangent, 1e-3);
  }
}

TEST(HoldInsteadOfReversingTest, BackwardStepsHoldAndForwardOnesStay) {
  // At a standstill: back 0.1 m per pose for two poses, then forward 0.3 m per pose.
  EgoCentricStates states(6, 4);
  const double x[6] = {0.0, -0.1, -0.2, 0.1, 0.4, 0.7};
  for (int k = 0; k < 6; ++k) states.row(k) << x[k], 0.01 * k, 1.0, 0.0;
  const EgoCentricStates sampled = states;
  HoldInsteadOfReversing(&states);
  EXPECT_EQ(states.row(1), sampled.row(0));
  EXPECT_EQ(states.row(2), sampled.row(0));
  for (int k = 3; k < 6; ++k) EXPECT_EQ(states.row(k), sampled.row(k)) << "pose " << k;

  // Backwards is measured along the previous heading: a sideways step with the heading turned
  // 90 degrees moves forward.
  EgoCentricStates turning(2, 4);
  turning.row(0) << 0.0, 0.0, 0.0, 1.0;
  turning.row(1) << -0.05, 0.5, 0.0, 1.0;
  const EgoCentricStates before = turning;
  HoldInsteadOfReversing(&turning);
  EXPECT_EQ(turning, before);
}

TEST(HeadingsAlongPathTest, BadOptionsAreRejectedByName) {
  DiffusionPlannerOptions options;
  options.heading = "positions";
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("heading must be model or path"), std::string::npos);
  options.heading = "path";
  options.path_heading.full_speed = 1.0;  // below min_speed
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("path_heading"), std::string::npos);
}

// A plan along +x at `speed` m/s (0.1 s poses), heading (1, 0).
EgoCentricStates StraightPlan(double speed, int poses = 31) {
  EgoCentricStates states(poses, 4);
  for (int k = 0; k < poses; ++k) states.row(k) << 0.1 * speed * k, 0.0, 1.0, 0.0;
  return states;
}

double StepLength(const EgoCentricStates& s, int k) {
  return std::hypot(s(k, 0) - s(k - 1, 0), s(k, 1) - s(k - 1, 1));
}

double Fade(double x) { return x >= 1.0 ? 0.0 : 1.0 - x * x * x * (10.0 - 15.0 * x + 6.0 * x * x); }

TEST(AnchorStartSpeedTest, StartsAtTheEgoSpeedAndRejoinsThePlansSpeed) {
  EgoCentricStates states = StraightPlan(5.0);
  AnchorStartSpeed(&states, 8.0, 10, 0.1);
  for (int k = 1; k <= 30; ++k) {
    // u_k = 5 + 3 w((k - 1) / 10): 8 m/s at k = 1, the plan's 5 m/s from k = 11 on.
    EXPECT_NEAR(StepLength(states, k), 0.1 * (5.0 + 3.0 * Fade((k - 1) / 10.0)), 1e-12) << k;
    EXPECT_EQ(states(k, 1), 0.0);
    EXPECT_EQ(states(k, 2), 1.0);
  }
  EXPECT_NEAR(StepLength(states, 1), 0.8, 1e-12);
}

TEST(AnchorStartSpeedTest, KeepsThePathsShape) {
  // A quarter circle of radius 20 m driven at 6 m/s; the ego drives 3 m/s: every re-timed pose
  // lies on the sampled polyline, further along it than the one before.
  EgoCentricStates arc(31, 4);
  for (int k = 0; k < 31; ++k) {
    const double a = 0.03 * k;
    arc.row(k) << 20.0 * std::sin(a), 20.0 * (1.0 - std::cos(a)), std::cos(a), std::sin(a);
  }
  EgoCentricStates states = arc;
  AnchorStartSpeed(&states, 3.0, 10, 0.1);
  EXPECT_NEAR(StepLength(states, 1), 0.3, 1e-9);
  for (int k = 1; k <= 30; ++k) {
    double nearest = 1e9;
    for (int j = 1; j <= 30; ++j) {
      const Eigen::Vector2d a = arc.block<1, 2>(j - 1, 0).transpose();
      const Eigen::Vector2d b = arc.block<1, 2>(j, 0).transpose();
      const Eigen::Vector2d p = states.block<1, 2>(k, 0).transpose();
      const double f = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (a + f * (b - a) - p).norm());
    }
    EXPECT_LT(nearest, 1e-9) << "pose " << k;
    EXPECT_NEAR(std::hypot(states(k, 2), states(k, 3)), 1.0, 1e-12);
    EXPECT_GT(StepLength(states, k), 0.0);
  }
}

TEST(AnchorStartSpeedTest, AStoppedPlanBecomesASmoothStop) {
  // The plan stands still while the ego drives 4 m/s: it now brakes to a stop over 10 poses,
  // ahead along the heading, instead of in 0.1 s.
  EgoCentricStates states = StraightPlan(0.0);
  AnchorStartSpeed(&states, 4.0, 10, 0.1);
  double x = 0.0;
  for (int k = 1; k <= 30; ++k) {
    x += 0.4 * Fade((k - 1) / 10.0);
    EXPECT_NEAR(states(k, 0), x, 1e-12) << k;
    EXPECT_EQ(states(k, 1), 0.0);
  }
  EXPECT_NEAR(StepLength(states, 1), 0.4, 1e-12);
  EXPECT_EQ(StepLength(states, 11), 0.0);
}

TEST(AnchorStartSpeedTest, OffOrAtTheEgoSpeedLeavesThePlan) {
  const EgoCentricStates plan = StraightPlan(5.0);
  EgoCentricStates off = plan;
  AnchorStartSpeed(&off, 9.0, 0, 0.1);
  EXPECT_EQ(off, plan);
  EgoCentricStates same = plan;
  AnchorStartSpeed(&same, 5.0, 10, 0.1);
  EXPECT_LT((same - plan).cwiseAbs().maxCoeff(), 1e-12);
  DiffusionPlannerOptions options;
  options.anchor_speed_poses = -1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("anchor_speed_poses"), std::string::npos);
}

TEST(CapSpeedUpTest, AFastPlanRisesFromTheEgoSpeedAtTheCap) {
  // The plan drives 10 m/s, the ego 2 m/s: u_k = min(10, 2 + 2 * 0.1 k), reached at k = 40 (past
  // the plan), so every pose lags on the same straight path.
  EgoCentricStates states = StraightPlan(10.0);
  CapSpeedUp(&states, 2.0, 2.0, 0.1);
  double x = 0.0;
  for (int k = 1; k <= 30; ++k) {
    x += 0.1 * (2.0 + 0.2 * k);
    EXPECT_NEAR(states(k, 0), x, 1e-12) << k;
    EXPECT_EQ(states(k, 1), 0.0);
    EXPECT_LE(states(k, 0), 1.0 * k);  // never ahead of the sample
  }
}

TEST(CapSpeedUpTest, SlowingDownOrAGentleRiseStaysAsSampled) {
  const EgoCentricStates plan = StraightPlan(5.0);
  EgoCentricStates slower = plan;
  CapSpeedUp(&slower, 9.0, 2.0, 0.1);  // the plan slows from 9 to 5 m/s in one step
  EXPECT_LT((slower - plan).cwiseAbs().maxCoeff(), 1e-12);
  EgoCentricStates gentle = plan;
  CapSpeedUp(&gentle, 4.9, 2.0, 0.1);  // +0.1 m/s in 0.1 s: 1 m/s^2
  EXPECT_LT((gentle - plan).cwiseAbs().maxCoeff(), 1e-12);
  EgoCentricStates off = plan;
  CapSpeedUp(&off, 0.0, 0.0, 0.1);
  EXPECT_EQ(off, plan);
  DiffusionPlannerOptions options;
  options.max_speed_up = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("max_speed_up must be >= 0"), std::string::npos) << error;
}

TEST(DenoiserTrainerTest, LossFallsOnARepeatedBatch) {
  DenoiserTrainerOptions options = TinyTraining("");
  options.lr_schedule = "constant";  // 30 steps are far past the end of the tiny run's cosine
  DenoiserTrainer trainer(options, Scenarios(), {});
  std::vector<int> batch;
  for (int i = 0; i < std::min(16, trainer.num_train_samples()); ++i) batch.push_back(i);
  ASSERT_GE(batch.size(), 8u);
  EXPECT_THROW(trainer.Step({trainer.num_train_samples()}, 1), std::out_of_range);
  const double first = trainer.Step(batch, 1);
  double last = first;
  for (int k = 0; k < 30; ++k) last = trainer.Step(batch, 1);
  EXPECT_LT(last, 0.5 * first);
}

// D2 x_i = x_{i+1} - 2 x_i + x_{i-1}: a pose moved by 1 gives D2 = 1, -2, 1 around it (6 in all);
// a constant offset or a constant velocity added to the poses gives 0.
TEST(SecondDifferenceErrorTest, CountsTheAccelerationErrorOnlyAndIsRejectedWhenNegative) {
  const torch::Tensor x0 = torch::randn({2, 6, 4});
  torch::Tensor moved = x0.clone();
  moved.index_put_({1, 3, 0}, moved.index({1, 3, 0}) + 1.0);
  EXPECT_NEAR(SecondDifferenceError(moved, x0).item<double>(), 6.0, 1e-5);
  const torch::Tensor ramp = torch::arange(6, torch::kFloat32).view({1, 6, 1});
  EXPECT_NEAR(SecondDifferenceError(x0 + 0.5 + 0.3 * ramp, x0).item<double>(), 0.0, 1e-9);

  // In training the term adds to the position loss: the same step with w > 0 reports more.
  DenoiserTrainerOptions options = TinyTraining("");
  const std::vector<int> batch = {0, 1, 2, 3, 4, 5, 6, 7};
  const double plain = DenoiserTrainer(options, Scenarios(), {}).Step(batch, 1);
  options.smoothness_weight = 100.0;
  const double smooth = DenoiserTrainer(options, Scenarios(), {}).Step(batch, 1);
  EXPECT_GT(smooth, plain * 1.01);
  options.smoothness_weight = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("smoothness_weight"), std::string::npos) << error;
}

// State dropout: rate 0 draws nothing and drops nothing, rate 1 drops every sample, and a rate
// in between drops about that share; the rate is validated by name.
TEST(ExpertSamplesTest, DynamicsDropoutDropsItsShareOfSamples) {
  AugmentationOptions aug;
  Rng rng(7);
  const Rng untouched = rng;
  EXPECT_FALSE(DropsDynamics(aug, rng));
  EXPECT_EQ(rng, untouched);
  aug.dynamics_dropout = 1.0;
  EXPECT_TRUE(DropsDynamics(aug, rng));
  aug.dynamics_dropout = 0.3;
  int dropped = 0;
  for (int k = 0; k < 10000; ++k) dropped += DropsDynamics(aug, rng);
  EXPECT_NEAR(dropped / 10000.0, 0.3, 0.015);
  aug.dynamics_dropout = 1.5;
  std::string error;
  EXPECT_FALSE(aug.IsValid(&error));
  EXPECT_NE(error.find("dynamics_dropout"), std::string::npos);
}

// The first-layer weights of the dynamics MLP of an ego_dynamics model: with every sample's
// speed and acceleration dropped their input is 0, so their gradient is exactly 0 and (without
// weight decay) steps leave them as they are; without dropout the same steps move them (after the
// first, which reaches only the zero-initialised output layer).
TEST(DenoiserTrainerTest, DynamicsDropoutZeroesTheSpeedInput) {
  auto first_layer_change = [](double dropout) {
    DenoiserTrainerOptions options = TinyTraining("");
    options.model.features().ego_dynamics = true;
    options.weight_decay = 0.0;
    options.augmentation.dynamics_dropout = dropout;
    DenoiserTrainer trainer(options, Scenarios(), {});
    torch::Tensor weight;
    for (const auto& item : trainer.net()->named_parameters()) {
      if (item.key().rfind("dynamics_mlp.0.", 0) == 0 && item.value().dim() == 2) {
        weight = item.value();
      }
    }
    EXPECT_TRUE(weight.defined());
    const torch::Tensor before = weight.detach().clone();
    for (int k = 0; k < 4; ++k) trainer.Step({0, 1, 2, 3, 4, 5, 6, 7}, 1 + k);
    return (weight.detach() - before).abs().max().item<double>();
  };
  EXPECT_EQ(first_layer_change(1.0), 0.0);
  EXPECT_GT(first_layer_change(0.0), 1e-6);
}

// Sum over parameters of |a - b|^2.
double SquaredDistance(DenoiserNet& a, DenoiserNet& b) {
  torch::NoGradGuard no_grad;
  double sum = 0.0;
  auto pa = a->parameters();
  auto pb = b->parameters();
  for (size_t i = 0; i < pa.size(); ++i) sum += (pa[i] - pb[i]).pow(2).sum().item<double>();
  return sum;
}

// Sum over parameters of |a|^2.
double SquaredNorm(DenoiserNet& a) {
  torch::NoGradGuard no_grad;
  double sum = 0.0;
  for (const torch::Tensor& p : a->parameters()) sum += p.pow(2).sum().item<double>();
  return sum;
}

// Data-parallel shards: 2 and 3 threads (the 3 shards of 16 samples are 5 + 5 + 6) follow one
// thread's loss curve and weights up to float rounding, and a thread count repeats itself exactly.
TEST(DenoiserTrainerTest, ShardedStepsFollowOneThread) {
  auto train = [](int threads) {
    DenoiserTrainerOptions options = TinyTraining("");
    options.threads = threads;
    auto trainer = std::make_unique<DenoiserTrainer>(options, Scenarios(), std::vector<Scenario>{});
    std::vector<int> batch;
    const int n = trainer->num_train_samples();
    for (int i = 0; i < 16; ++i) batch.push_back(i * n / 16);
    std::vector<double> losses;
    for (int k = 0; k < 4; ++k) losses.push_back(trainer->Step(batch, 10 + k));
    return std::make_pair(std::move(trainer), losses);
  };
  auto [one, one_losses] = train(1);
  const double weights = SquaredNorm(one->net());
  for (int threads : {2, 3}) {
    auto [many, losses] = train(threads);
    for (size_t k = 0; k < losses.size(); ++k) {
      EXPECT_NEAR(losses[k], one_losses[k], 1e-5 * one_losses[k]) << threads << " step " << k;
    }
    EXPECT_LT(SquaredDistance(many->net(), one->net()), 1e-9 * weights) << threads;
    EXPECT_LT(SquaredDistance(many->ema(), one->ema()), 1e-9 * weights) << threads;
    auto [again, repeated] = train(threads);
    EXPECT_EQ(repeated, losses) << threads;
    EXPECT_EQ(SquaredDistance(again->net(), many->net()), 0.0) << threads;
  }
}

// With the decay warmed up (d_k = min(d, (1 + k) / (10 + k))), the average follows the trained
// weights from the first steps instead of keeping d^k of the random initialisation.
// ||ema - net||^2 / ||initial - net||^2 after 20 steps on one batch.
double EmaLagAfterTwentySteps(bool warmup) {
  DenoiserTrainerOptions options = TinyTraining("");
  options.ema_decay = 0.999;
  options.ema_warmup = warmup;
  DenoiserTrainer trainer(options, Scenarios(), {});
  std::vector<int> batch;
  for (int i = 0; i < std::min(16, trainer.num_train_samples()); ++i) batch.push_back(i);
  DenoiserNet initial(options.model);
  {
    torch::NoGradGuard no_grad;
    auto src = trainer.ema()->parameters();
    auto dst = initial->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  }
  for (int k = 0; k < 20; ++k) trainer.Step(batch, 1);
  const double init_to_net = SquaredDistance(initial, trainer.net());
  EXPECT_GT(init_to_net, 0.0);
  return SquaredDistance(trainer.ema(), trainer.net()) / init_to_net;
}

// With the decay warmed up (d_k = min(d, (1 + k) / (10 + k))), the average follows the trained
// weights from the first steps; a fixed 0.999 keeps ~98 % of the random initialisation.
TEST(DenoiserTrainerTest, EmaWarmupFollowsTheTrainedWeightsEarly) {
  EXPECT_LT(EmaLagAfterTwentySteps(true), 0.25);
  EXPECT_GT(EmaLagAfterTwentySteps(false), 0.8);
}

TEST(DenoiserTrainerTest, LearningRateWarmsUpHoldsThenDecaysByCosine) {
  DenoiserTrainerOptions o;
  o.learning_rate = 1e-3;
  o.warmup_steps = 100;
  o.epochs = 4;
  o.lr_decay_from_epoch = 2;
  o.min_lr_fraction = 0.1;
  const int per_epoch = 1000;
  EXPECT_NEAR(LearningRateAt(o, 0, per_epoch), 1e-4, 1e-12);     // 0.1 lr0 at step 0
  EXPECT_NEAR(LearningRateAt(o, 50, per_epoch), 5.5e-4, 1e-12);  // halfway through warm-up
  EXPECT_NEAR(LearningRateAt(o, 1999, per_epoch), 1e-3, 1e-12);  // constant until epoch 2
  // Halfway through the decay (epoch 3): f + (1 - f) / 2.
  EXPECT_NEAR(LearningRateAt(o, 3000, per_epoch), 1e-3 * 0.55, 1e-12);
  EXPECT_NEAR(LearningRateAt(o, 4000, per_epoch), 1e-4, 1e-12);  // f lr0 at the end
  EXPECT_NEAR(LearningRateAt(o, 9000, per_epoch), 1e-4, 1e-12);  // and after it
  for (int s = 2000; s < 4000; s += 100) {
    EXPECT_GT(LearningRateAt(o, s, per_epoch), LearningRateAt(o, s + 100, per_epoch)) << s;
  }
  o.lr_schedule = "constant";
  EXPECT_NEAR(LearningRateAt(o, 3000, per_epoch), 1e-3, 1e-12);
  std::string error;
  o.lr_schedule = "linear";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("linear"), std::string::npos) << error;
  o.lr_schedule = "cosine";
  o.lr_decay_from_epoch = 4;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("lr_decay_from_epoch"), std::string::npos) << error;
}

TEST(DenoiserTrainerTest, RunIsDeterministicAndResumes) {
  namespace fs = std::filesystem;
  const std::string a = (fs::temp_directory_path() / "g2dp_train_a").string();
  const std::string b = (fs::temp_directory_path() / "g2dp_train_b").string();
  fs::remove_all(a);
  fs::remove_all(b);
  const std::vector<Scenario> val = {Scenarios()[1]};
  const std::vector<EpochMetrics> full = DenoiserTrainer(TinyTraining(a), Scenarios(), val).Run();
  ASSERT_EQ(full.size(), 2u);
  EXPECT_GT(full[1].val_ade, 0.0);
  EXPECT_TRUE(std::isfinite(full[1].val_fde));
  DenoiserTrainerOptions first = TinyTraining(b);
  first.epochs = 1;
  DenoiserTrainer(first, Scenarios(), val).Run();
  const std::vector<EpochMetrics> resumed =
      DenoiserTrainer(TinyTraining(b), Scenarios(), val).Run();
  ASSERT_EQ(resumed.size(), 1u);
  EXPECT_EQ(resumed[0].epoch, 2);
  EXPECT_DOUBLE_EQ(resumed[0].train_loss, full[1].train_loss);
  EXPECT_DOUBLE_EQ(resumed[0].val_ade, full[1].val_ade);
  for (const char* file : {"model.pt", "model.yaml", "loss.csv", "val.csv", "metrics.json"}) {
    EXPECT_TRUE(fs::exists(a + "/" + file)) << file;
  }
  // The checkpoint loads as a planner.
  DiffusionPlannerOptions options;
  options.checkpoint = a;
  EXPECT_NO_THROW(DiffusionPlanner::FromOptions(options));
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
}  // namespace g2dp
