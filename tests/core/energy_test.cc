// The energy layer: quadratic term, weighted sums and the finite-difference gradient checker.
#include "core/energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tests/testing/test_energies.h"

namespace g2dp {
namespace {

using testing::QuadraticEnergy;
using testing::WaypointEnergy;

Trajectory Wavy(int n) {
  Trajectory t;
  for (int k = 0; k < n; ++k) t.poses.push_back({1.0 * k, 0.3 * std::sin(k), 0.1 * k - 0.4});
  return t;
}

// e_k = x^2 + sin(y) heading, exact gradient.
class GoodTerm : public WaypointEnergy {
 public:
  std::string_view name() const override { return "good"; }

 protected:
  double ValueAtWaypoint(int /*k*/, const Pose2& p, double* grad) const override {
    if (grad) {
      grad[0] = 2.0 * p.x;
      grad[1] = std::cos(p.y) * p.heading;
      grad[2] = std::sin(p.y);
    }
    return p.x * p.x + std::sin(p.y) * p.heading;
  }
};

// e_k = x^2 with the factor 2 forgotten in the gradient.
class WrongGradientTerm : public WaypointEnergy {
 public:
  std::string_view name() const override { return "wrong"; }

 protected:
  double ValueAtWaypoint(int /*k*/, const Pose2& p, double* grad) const override {
    if (grad) {
      grad[0] = p.x;
      grad[1] = 0.0;
      grad[2] = 0.0;
    }
    return p.x * p.x;
  }
};

// Correct in x and y but never writes the heading entry (whose true value is 0).
class UntouchedHeadingTerm : public EnergyTerm {
 public:
  std::string_view name() const override { return "untouched"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override {
    *value = 0.0;
    if (grad && grad->rows() != x.size()) grad->resize(x.size(), 3);
    for (int k = 0; k < x.size(); ++k) {
      *value += x.poses[k].x + x.poses[k].y;
      if (grad) {
        (*grad)(k, 0) = 1.0;
        (*grad)(k, 1) = 1.0;
      }
    }
    return true;
  }
};

// Wrong only at pose 0 (x gradient off by one).
class WrongAtFirstPoseTerm : public WaypointEnergy {
 public:
  std::string_view name() const override { return "wrong_first"; }

 protected:
  double ValueAtWaypoint(int k, const Pose2& p, double* grad) const override {
    if (grad) {
      grad[0] = 2.0 * p.x + (k == 0 ? 1.0 : 0.0);
      grad[1] = 0.0;
      grad[2] = 0.0;
    }
    return p.x * p.x;
  }
};

TEST(QuadraticEnergyTest, KnownValueAndGradient) {
  Trajectory reference;
  reference.poses = {{0, 0, 0}, {0, 0, 0}};
  QuadraticEnergy energy(reference, {1.0, 2.0});
  Trajectory x;
  x.poses = {{0, 0, 0}, {1, 2, 0.5}};
  double value = 0.0;
  TrajectoryGradient grad;
  ASSERT_TRUE(energy.Evaluate(x, &value, &grad));
  EXPECT_NEAR(value, 2.0 * (1 + 4 + 0.25), 1e-12);
  ASSERT_EQ(grad.rows(), 2);
  EXPECT_NEAR(grad(1, 0), 4.0, 1e-12);
  EXPECT_NEAR(grad(1, 1), 8.0, 1e-12);
  EXPECT_NEAR(grad(1, 2), 2.0, 1e-12);
  EXPECT_NEAR(grad.row(0).norm(), 0.0, 1e-12);
}

TEST(QuadraticEnergyTest, HeadingErrorIsWrapped) {
  Trajectory reference;
  reference.poses = {{0, 0, kPi - 0.1}};
  QuadraticEnergy energy(reference, {});
  Trajectory x;
  x.poses = {{0, 0, -kPi + 0.1}};
  double value = 0.0;
  ASSERT_TRUE(energy.Evaluate(x, &value, nullptr));
  EXPECT_NEAR(value, 0.04, 1e-12);
}

TEST(QuadraticEnergyTest, RejectsBadInput) {
  const Trajectory reference = Wavy(4);
  EXPECT_THROW(QuadraticEnergy(reference, {1.0, 2.0}), std::invalid_argument);
  QuadraticEnergy energy(reference, {});
  double value = 0.0;
  EXPECT_FALSE(energy.Evaluate(Wavy(3), &value, nullptr));
  Trajectory nan = Wavy(4);
  nan.poses[2].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(energy.Evaluate(nan, &value, nullptr));
}

TEST(GradientCheckTest, PassesForCorrectTerms) {
  const Trajectory x = Wavy(8);
  Trajectory reference = Wavy(8);
  for (Pose2& p : reference.poses) p.y += 1.0;
  const GradientCheckResult quad =
      CheckEnergyGradient(QuadraticEnergy(reference, std::vector<double>(8, 0.7)), x);
  EXPECT_TRUE(quad.ok) << quad.message;
  EXPECT_LT(quad.max_abs_error, 1e-5);
  const GradientCheckResult good = CheckEnergyGradient(GoodTerm(), x);
  EXPECT_TRUE(good.ok) << good.message;
}

TEST(GradientCheckTest, DetectsWrongGradient) {
  const GradientCheckResult r = CheckEnergyGradient(WrongGradientTerm(), Wavy(5));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worst_component, 0);
  EXPECT_EQ(r.worst_pose, 4);  // largest x, largest error
  EXPECT_NEAR(r.max_abs_error, 4.0, 1e-4);
  EXPECT_NE(r.message.find("wrong"), std::string::npos);
}

TEST(GradientCheckTest, DetectsUntouchedEntriesThroughSentinel) {
  const GradientCheckResult r = CheckEnergyGradient(UntouchedHeadingTerm(), Wavy(3));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worst_component, 2);
}

TEST(GradientCheckTest, SkipsFixedPoses) {
  EXPECT_FALSE(CheckEnergyGradient(WrongAtFirstPoseTerm(), Wavy(4)).ok);
  const GradientCheckResult r =
      CheckEnergyGradient(WrongAtFirstPoseTerm(), Wavy(4), 1e-5, 1e-5, 1e-3, {0});
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(WeightedSumTest, ValueGradientAndBreakdown) {
  const Trajectory x = Wavy(6);
  Trajectory reference = Wavy(6);
  for (Pose2& p : reference.poses) p.x -= 0.5;
  WeightedSum sum;
  EXPECT_TRUE(sum.empty());
  sum.Add(std::make_unique<QuadraticEnergy>(reference, std::vector<double>{}), 2.0);
  sum.Add(std::make_unique<GoodTerm>(), 0.5);
  double quad_value = 0.0, good_value = 0.0, total = 0.0;
  TrajectoryGradient quad_grad, good_grad, grad;
  ASSERT_TRUE(QuadraticEnergy(reference, {}).Evaluate(x, &quad_value, &quad_grad));
  ASSERT_TRUE(GoodTerm().Evaluate(x, &good_value, &good_grad));
  ASSERT_TRUE(sum.Evaluate(x, &total, &grad));
  EXPECT_NEAR(total, 2.0 * quad_value + 0.5 * good_value, 1e-12);
  EXPECT_NEAR((grad - (2.0 * quad_grad + 0.5 * good_grad)).norm(), 0.0, 1e-12);
  ASSERT_EQ(sum.last_values().size(), 2u);
  EXPECT_NEAR(sum.last_values()[0], quad_value, 1e-12);
  EXPECT_NEAR(sum.last_values()[1], good_value, 1e-12);
  EXPECT_NE(sum.Breakdown().find("quadratic="), std::string::npos);
  EXPECT_NE(sum.Breakdown().find("good="), std::string::npos);
  EXPECT_NE(sum.Breakdown().find("*0.5"), std::string::npos);
  // Without a gradient buffer the value is the same.
  double value_only = 0.0;
  ASSERT_TRUE(sum.Evaluate(x, &value_only, nullptr));
  EXPECT_DOUBLE_EQ(value_only, total);
  const GradientCheckResult check = CheckEnergyGradient(sum, x);
  EXPECT_TRUE(check.ok) << check.message;
}

TEST(WeightedSumTest, FailsWhenATermFails) {
  WeightedSum sum;
  sum.Add(std::make_unique<QuadraticEnergy>(Wavy(3), std::vector<double>{}), 1.0);
  double value = 0.0;
  EXPECT_FALSE(sum.Evaluate(Wavy(4), &value, nullptr));  // size mismatch inside the term
  WeightedSum empty;
  TrajectoryGradient grad;
  ASSERT_TRUE(empty.Evaluate(Wavy(4), &value, &grad));
  EXPECT_DOUBLE_EQ(value, 0.0);
  EXPECT_EQ(grad.rows(), 4);
  EXPECT_DOUBLE_EQ(grad.norm(), 0.0);
}

}  // namespace
}  // namespace g2dp
