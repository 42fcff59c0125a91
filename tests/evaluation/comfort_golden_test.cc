// Savitzky-Golay and the six comfort series against SciPy: golden vectors made by
// tests/evaluation/golden/make_comfort_golden.py (scipy.signal.savgol_filter and nuPlan's state
// extractors replicated in numpy) for a non-polynomial signal, non-polynomial accelerations and a
// heading with two kinks that crosses +-pi. Polynomial inputs pass any window; these do not.
#include <gtest/gtest.h>

#include "core/savitzky_golay.h"
#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

const nlohmann::json& Golden() {
  static const nlohmann::json golden = testing::ReadGolden("comfort_golden.json");
  return golden;
}

std::vector<double> Vec(const nlohmann::json& j) { return j.get<std::vector<double>>(); }

TEST(SavitzkyGolayGoldenTest, MatchesScipyOnANonPolynomialSignal) {
  ASSERT_GE(Golden()["savgol"].size(), 8u);
  for (const nlohmann::json& c : Golden()["savgol"]) {
    const int window = c["window"], order = c["order"], deriv = c["deriv"];
    const std::vector<double> y =
        SavitzkyGolayFilter(Vec(c["x"]), window, order, deriv, c["delta"].get<double>());
    const std::vector<double> expected = Vec(c["y"]);
    ASSERT_EQ(y.size(), expected.size());
    for (size_t i = 0; i < y.size(); ++i) {
      EXPECT_NEAR(y[i], expected[i], 1e-9 * (1.0 + std::abs(expected[i])))
          << "window " << window << " order " << order << " deriv " << deriv << " i " << i;
    }
  }
}

TEST(SavitzkyGolayGoldenTest, AnotherWindowOrOrderWouldNotMatch) {
  // The golden vectors pin the parameters: window 5 against 7, order 2 against 3 differ by far
  // more than the tolerance on this signal.
  const nlohmann::json& c = Golden()["savgol"][1];  // window 5, order 2, deriv 1
  ASSERT_EQ(c["window"], 5);
  const std::vector<double> x = Vec(c["x"]), expected = Vec(c["y"]);
  double diff7 = 0.0, diff3 = 0.0;
  const std::vector<double> w7 = SavitzkyGolayFilter(x, 7, 2, 1, 0.1);
  const std::vector<double> o3 = SavitzkyGolayFilter(x, 5, 3, 1, 0.1);
  for (size_t i = 0; i < x.size(); ++i) {
    diff7 = std::max(diff7, std::abs(w7[i] - expected[i]));
    diff3 = std::max(diff3, std::abs(o3[i] - expected[i]));
  }
  EXPECT_GT(diff7, 1e-3);
  EXPECT_GT(diff3, 1e-3);
}

std::vector<EgoState> EgoOf(const nlohmann::json& c) {
  const std::vector<long long> t = c["time_us"].get<std::vector<long long>>();
  const std::vector<double> heading = Vec(c["heading"]), ax = Vec(c["ax"]), ay = Vec(c["ay"]),
                            yaw_rate = Vec(c["state_yaw_rate"]),
                            yaw_acc = Vec(c["state_yaw_acceleration"]);
  std::vector<EgoState> ego;
  for (size_t i = 0; i < t.size(); ++i) {
    EgoState e = testing::Ego(static_cast<double>(t[i]) / 1e6, i * 1.0, 0.0, heading[i], 10.0);
    e.ax = ax[i];
    e.ay = ay[i];
    e.yaw_rate = yaw_rate[i];
    e.yaw_acceleration = yaw_acc[i];
    ego.push_back(e);
  }
  return ego;
}

void ExpectSeries(const std::vector<double>& got, const nlohmann::json& expected,
                  const std::string& what) {
  const std::vector<double> e = Vec(expected);
  ASSERT_EQ(got.size(), e.size()) << what;
  // Both sides are rounded to 8 decimals: equal, or one rounding step apart at a tie.
  for (size_t i = 0; i < e.size(); ++i) EXPECT_NEAR(got[i], e[i], 1.01e-8) << what << " i " << i;
}

TEST(ComfortGoldenTest, SixSeriesMatchNuplanOnScipy) {
  ASSERT_GE(Golden()["comfort"].size(), 4u);
  for (const nlohmann::json& c : Golden()["comfort"]) {
    const std::string name = c["name"];
    const EgoComfortSeries s = ComputeComfortSeries(EgoOf(c), VehicleParameters{});
    ExpectSeries(s.lon_acceleration, c["lon_acceleration"], name + " lon_acceleration");
    ExpectSeries(s.lat_acceleration, c["lat_acceleration"], name + " lat_acceleration");
    ExpectSeries(s.lon_jerk, c["lon_jerk"], name + " lon_jerk");
    ExpectSeries(s.jerk, c["jerk"], name + " jerk");
    ExpectSeries(s.yaw_rate, c["yaw_rate"], name + " yaw_rate");
    ExpectSeries(s.yaw_acceleration, c["yaw_acceleration"], name + " yaw_acceleration");
  }
}

TEST(ComfortGoldenTest, ScoreAndFirstViolationMatch) {
  for (const nlohmann::json& c : Golden()["comfort"]) {
    const ComfortResult r = EgoIsComfortable(EgoOf(c), VehicleParameters{});
    EXPECT_EQ(r.score, c["score"].get<double>()) << c["name"];
    EXPECT_EQ(r.first_violation, c["first_violation"].get<std::string>()) << c["name"];
  }
}

}  // namespace
}  // namespace g2dp
