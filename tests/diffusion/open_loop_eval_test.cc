#include "diffusion/open_loop_eval.h"

#include <gtest/gtest.h>

#include <cmath>

#include "diffusion/expert_samples.h"
#include "scenarios/scenario_generator.h"

namespace g2dp {
namespace {

const std::vector<Scenario>& Logs() {
  static const std::vector<Scenario> logs = [] {
    GeneratorOptions options;
    options.duration = 5.0;
    return std::vector<Scenario>{
        SimulateScenario(options, "high_magnitude_speed", "ol_a", 21).scenario,
        SimulateScenario(options, "starting_left_turn", "ol_b", 22).scenario};
  }();
  return logs;
}

// Predicts the same normalised x0 = 0 for every input: the plan's poses all lie at the
// normalisation mean, (10 m, 0 m) ahead of the ego.
class ConstantDenoiser : public SceneDenoiser {
 public:
  explicit ConstantDenoiser(int future_poses) { features_.future_poses = future_poses; }
  std::string_view name() const override { return "constant"; }
  void Condition(const SceneFeatures&) override {}
  torch::Tensor PredictX0(const torch::Tensor& x_t, double) override {
    return torch::zeros_like(x_t);
  }
  const FeatureOptions& feature_options() const override { return features_; }

 private:
  FeatureOptions features_;
};

TEST(OpenLoopEvalTest, EvenlySpreadFramesKeepTheirShareAndAFullFuture) {
  const std::vector<LoggedFrame> all = EvenlySpreadFrames(Logs(), 30, 0);
  size_t expected = 0;
  for (const Scenario& s : Logs()) expected += SampleFrames(s, 30).size();
  ASSERT_EQ(all.size(), expected);
  const std::vector<LoggedFrame> some = EvenlySpreadFrames(Logs(), 30, 5);
  ASSERT_EQ(some.size(), 5u);
  for (size_t i = 0; i < some.size(); ++i) {
    EXPECT_EQ(some[i].scenario, all[i * all.size() / 5].scenario);
    EXPECT_EQ(some[i].frame, all[i * all.size() / 5].frame);
  }
  // A longer horizon leaves fewer frames, each with its future in the log.
  const std::vector<LoggedFrame> longer = EvenlySpreadFrames(Logs(), 40, 0);
  EXPECT_LT(longer.size(), all.size());
  for (const LoggedFrame& f : longer) {
    EXPECT_LE(f.frame + 40, static_cast<int>(Logs()[f.scenario].expert_log.size()) - 1);
  }
}

TEST(OpenLoopEvalTest, DisplacementsOfAKnownPlan) {
  ConstantDenoiser denoiser(30);
  const std::vector<LoggedFrame> frames = EvenlySpreadFrames(Logs(), 30, 6);
  const std::vector<std::vector<double>> d =
      PlanDisplacements(denoiser, DpmSolverOptions{}, Logs(), frames, 7);
  ASSERT_EQ(d.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const Scenario& s = Logs()[frames[i].scenario];
    const EgoCentricStates expert =
        ExpertFuture(s, frames[i].frame, 30).ToEgoCentric(s.expert_log[frames[i].frame].pose);
    ASSERT_EQ(d[i].size(), 30u);
    for (int k = 1; k <= 30; ++k) {
      EXPECT_NEAR(d[i][k - 1], std::hypot(10.0 - expert(k, 0), expert(k, 1)), 1e-4)
          << s.id << " frame " << frames[i].frame << " pose " << k;
    }
  }
  const std::vector<double> row = {1.0, 2.0, 6.0};
  EXPECT_DOUBLE_EQ(AverageDisplacement(row, 2), 1.5);
  EXPECT_DOUBLE_EQ(AverageDisplacement(row, 3), 3.0);
  EXPECT_DOUBLE_EQ(FinalDisplacement(row, 2), 2.0);
  EXPECT_THROW(AverageDisplacement(row, 4), std::invalid_argument);
  EXPECT_THROW(FinalDisplacement(row, 0), std::invalid_argument);
}

TEST(OpenLoopEvalTest, AFrameWithoutTheFutureIsNamed) {
  ConstantDenoiser denoiser(30);
  const Scenario& s = Logs()[0];
  const LoggedFrame last{0, static_cast<int>(s.expert_log.size()) - 10};
  try {
    PlanDisplacements(denoiser, DpmSolverOptions{}, Logs(), {last}, 7);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(s.id), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("frame " + std::to_string(last.frame)), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace g2dp
