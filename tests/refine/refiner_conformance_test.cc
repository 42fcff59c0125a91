// Every registered refiner, created from its default options, on the same requests: it never
// throws; on a valid request it returns >= 2 finite poses starting at the ego pose with dt > 0 and
// a summary naming it, either refined (ok()) or the input with a reason; with shared energy terms
// in the request the same holds; an invalid request comes back as kInvalidInput with the reason.
// A new refiner registered in RegisterBuiltinRefiners is checked here without a new test.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "refine/refiner.h"
#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

const RefinerRegistry& Refiners() {
  static const RefinerRegistry* registry = new RefinerRegistry(MakeRefinerRegistry());
  return *registry;
}

std::unique_ptr<Refiner> Create(const std::string& name) {
  return CreateRefiner(Refiners(), ConfigNode::FromString("type: " + name));
}

void ExpectUsable(const RefineResult& result, const RefineRequest& request,
                  const std::string& name) {
  EXPECT_EQ(result.summary.refiner, name);
  ASSERT_GE(result.trajectory.size(), 2) << result.summary.BriefReport();
  EXPECT_GT(result.trajectory.dt, 0.0);
  const Pose2& ego = request.input->ego.pose;
  EXPECT_NEAR(result.trajectory.poses[0].x, ego.x, 1e-6);
  EXPECT_NEAR(result.trajectory.poses[0].y, ego.y, 1e-6);
  for (const Pose2& p : result.trajectory.poses) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading));
  }
  EXPECT_TRUE(result.summary.ok() || !result.summary.fallback_reason.empty())
      << result.summary.BriefReport();
}

class RefinerConformanceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(RefinerConformanceTest, RefinesAValidRequestWithAndWithoutEnergies) {
  auto scene = testing::MakeStraightScene(8.0);
  testing::AddStaticObstacle(scene.get(), 25.0, 3.0);
  const RefineRequest request = testing::RequestOf(*scene);
  const auto refiner = Create(GetParam());
  EXPECT_EQ(refiner->name(), GetParam());
  RefineResult plain;
  ASSERT_NO_THROW(plain = refiner->Refine(request));
  ExpectUsable(plain, request, GetParam());

  WeightedSum energy;
  energy.Add(std::make_unique<testing::TestClearanceEnergy>(std::vector<Vec2>{Vec2(25.0, 3.0)}, 4.0,
                                                            1.461),
             1.0);
  RefineRequest with_energy = request;
  with_energy.energy = &energy;
  RefineResult energised;
  ASSERT_NO_THROW(energised = Create(GetParam())->Refine(with_energy));
  ExpectUsable(energised, with_energy, GetParam());
}

TEST_P(RefinerConformanceTest, AnInvalidRequestComesBackAsInvalidInput) {
  const auto refiner = Create(GetParam());
  RefineRequest empty;
  RefineResult result;
  ASSERT_NO_THROW(result = refiner->Refine(empty));
  EXPECT_EQ(result.summary.status, RefineStatus::kInvalidInput) << result.summary.BriefReport();
  EXPECT_FALSE(result.summary.fallback_reason.empty());

  auto scene = testing::MakeStraightScene(5.0);
  RefineRequest short_sample = testing::RequestOf(*scene);
  Trajectory one = scene->sample;
  one.poses.resize(1);
  short_sample.sample = &one;
  ASSERT_NO_THROW(result = refiner->Refine(short_sample));
  EXPECT_EQ(result.summary.status, RefineStatus::kInvalidInput) << result.summary.BriefReport();
}

INSTANTIATE_TEST_SUITE_P(AllRegisteredRefiners, RefinerConformanceTest,
                         ::testing::ValuesIn(Refiners().Names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace g2dp
