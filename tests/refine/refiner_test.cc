// The refiner interface: status names, config-driven creation through the registry (unknown
// types and keys are errors naming the near miss), the none refiner, request validation, and the
// rigid re-attachment of a longer sample's tail.
#include "refine/refiner.h"

#include <gtest/gtest.h>

#include "refine/ipopt_refiner.h"
#include "refine/nlp_refine.h"
#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

TEST(RefineStatusTest, NamesRoundTrip) {
  for (RefineStatus s :
       {RefineStatus::kSuccess, RefineStatus::kApproximate, RefineStatus::kBudgetExceeded,
        RefineStatus::kFailed, RefineStatus::kInvalidInput, RefineStatus::kSkipped}) {
    EXPECT_EQ(StringToRefineStatus(RefineStatusToString(s)), s);
  }
  EXPECT_THROW(StringToRefineStatus("sucess"), std::invalid_argument);
}

TEST(RefinerRegistryTest, BuiltinsAreRegistered) {
  const RefinerRegistry registry = MakeRefinerRegistry();
  EXPECT_TRUE(registry.Contains("none"));
  EXPECT_TRUE(registry.Contains("ipopt"));
  EXPECT_TRUE(registry.Contains("nlopt"));
}

TEST(RefinerRegistryTest, CreatesFromConfigWithOptions) {
  const RefinerRegistry registry = MakeRefinerRegistry();
  ConfigNode node = ConfigNode::FromString(
      "type: ipopt\nipopt:\n  max_iter: 7\n  nlp:\n"
      "    max_jerk: 5.0\n");
  std::unique_ptr<Refiner> refiner = CreateRefiner(registry, node);
  ASSERT_EQ(refiner->name(), "ipopt");
  const auto* ipopt = dynamic_cast<const IpoptRefiner*>(refiner.get());
  ASSERT_NE(ipopt, nullptr);
  EXPECT_EQ(ipopt->options().max_iter, 7);
  EXPECT_EQ(ipopt->options().nlp.max_jerk, 5.0);
  EXPECT_EQ(CreateRefiner(registry, ConfigNode())->name(), "none");
}

TEST(RefinerRegistryTest, UnknownTypeAndKeysNameTheNearMiss) {
  const RefinerRegistry registry = MakeRefinerRegistry();
  try {
    CreateRefiner(registry, ConfigNode::FromString("type: ipot"));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ipopt"), std::string::npos) << e.what();
  }
  try {
    CreateRefiner(registry, ConfigNode::FromString("type: ipopt\nipopt:\n  max_itr: 3"));
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_iter"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CreateRefiner(registry, ConfigNode::FromString("type: ipopt\nipopot: {}")),
               ConfigError);
  EXPECT_THROW(
      CreateRefiner(registry, ConfigNode::FromString("type: nlopt\nnlopt:\n  max_eval: 0")),
      ConfigError);
}

TEST(RefinerRegistryTest, ShippedConfigsCreateTheirRefiners) {
  const RefinerRegistry registry = MakeRefinerRegistry();
  for (const char* name : {"ipopt", "nlopt", "pdm"}) {
    const std::string path =
        std::string(G2DP_SOURCE_DIR) + "/experiments/configs/refine_" + name + ".yaml";
    const ConfigNode config = ConfigNode::FromFile(path);
    std::unique_ptr<Refiner> refiner = CreateRefiner(registry, config.Child("refiner"));
    EXPECT_EQ(refiner->name(), name) << path;
  }
}

TEST(NoneRefinerTest, ReturnsTheSampleUnchanged) {
  auto scene = testing::MakeStraightScene(5.0);
  RefineRequest request;
  request.sample = &scene->sample;
  request.input = &scene->input;
  NoneRefiner refiner;
  const RefineResult result = refiner.Refine(request);
  EXPECT_EQ(result.summary.status, RefineStatus::kSkipped);
  EXPECT_TRUE(result.summary.ok());
  ASSERT_EQ(result.trajectory.size(), scene->sample.size());
  EXPECT_EQ(result.trajectory.poses[7].x, scene->sample.poses[7].x);
  EXPECT_NE(result.summary.BriefReport().find("none: skipped"), std::string::npos);
}

TEST(ValidateRequestTest, MissingPiecesAreInvalidInput) {
  RefineRequest request;
  RefineResult result;
  EXPECT_FALSE(ValidateRequest(request, "x", &result));
  EXPECT_EQ(result.summary.status, RefineStatus::kInvalidInput);
  auto scene = testing::MakeStraightScene(5.0);
  request.sample = &scene->sample;
  request.input = &scene->input;
  EXPECT_TRUE(ValidateRequest(request, "x", &result));
  WeightedSum energy;
  energy.Add(nullptr, 1.0);
  request.energy = &energy;
  EXPECT_FALSE(ValidateRequest(request, "x", &result));
  EXPECT_NE(result.summary.fallback_reason.find("null energy"), std::string::npos);
}

TEST(AttachTailTest, TailFollowsTheRefinedEndRigidly) {
  const Pose2 origin{10.0, -3.0, 0.5};
  const Trajectory sample = testing::RolloutSample(origin, 5.0, 0.0, 0.05, 41, 0.1);
  Trajectory refined = sample.InFrame(origin);
  refined.poses.resize(31);
  for (Pose2& p : refined.poses) p.y += 0.5;  // a lateral shift in the ego frame
  const Trajectory out = AttachTail(refined, sample, origin);
  ASSERT_EQ(out.size(), 41);
  // The relative motion between consecutive tail poses is unchanged.
  for (int k = 31; k < 41; ++k) {
    const Pose2 a = ToLocal(sample.poses[k - 1], sample.poses[k]);
    const Pose2 b = ToLocal(out.poses[k - 1], out.poses[k]);
    EXPECT_NEAR(a.x, b.x, 1e-9);
    EXPECT_NEAR(a.y, b.y, 1e-9);
    EXPECT_NEAR(WrapAngle(a.heading - b.heading), 0.0, 1e-9);
  }
  const Pose2 shifted = ToLocal(origin, out.poses[20]);
  EXPECT_NEAR(shifted.y, sample.InFrame(origin).poses[20].y + 0.5, 1e-9);
}

}  // namespace
}  // namespace g2dp
