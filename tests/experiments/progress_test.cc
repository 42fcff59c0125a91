// Progress lines in log mode: one per finished tenth, and one whenever the interval passed. The
// ETA scales the elapsed time by the weight left over the weight done.
#include "experiments/sweep/progress.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace g2dp {
namespace {

int Lines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

TEST(ProgressTest, LogModeWritesOneLinePerTenth) {
  std::ostringstream out;
  Progress progress("experiment x", 100, 0, &out);
  for (int k = 0; k < 100; ++k) progress.Done();
  progress.Finish();
  EXPECT_EQ(Lines(out.str()), 10);
  EXPECT_NE(out.str().find("experiment x: 10 % (10/100)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("experiment x: 100 % (100/100)"), std::string::npos) << out.str();
}

TEST(ProgressTest, LogModeAlsoWritesWhenTheIntervalPassed) {
  std::ostringstream out;
  Progress progress("experiment x", 1000, 0, &out);
  progress.set_log_interval(0.0);  // every item is "too long" since the last line
  for (int k = 0; k < 7; ++k) progress.Done();
  EXPECT_EQ(Lines(out.str()), 7);
  EXPECT_NE(out.str().find("0 % (3/1000)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("ETA"), std::string::npos);
}

TEST(ProgressTest, LiveModeRewritesOneLine) {
  std::ostringstream out;
  Progress progress("simulate idm", 3, 1, &out);
  for (int k = 0; k < 3; ++k) progress.Done();
  progress.Finish();
  EXPECT_EQ(Lines(out.str()), 1);
  EXPECT_NE(out.str().find("\rsimulate idm [3/3]"), std::string::npos);
}

TEST(ProgressTest, EtaScalesTheElapsedTimeByTheWeightLeft) {
  EXPECT_DOUBLE_EQ(Progress::Eta(60.0, 1.0, 4.0), 180.0);  // a quarter done in a minute
  EXPECT_DOUBLE_EQ(Progress::Eta(60.0, 6.0, 8.0), 20.0);   // three quarters of the weight
  EXPECT_DOUBLE_EQ(Progress::Eta(60.0, 0.0, 8.0), 0.0);    // nothing done yet: no estimate
  EXPECT_DOUBLE_EQ(Progress::Eta(60.0, 9.0, 8.0), 0.0);    // heavier than expected: never < 0
}

// Items done count the lines; their weights only the ETA: the light half of the items done
// leaves most of the weight, and the line says so.
TEST(ProgressTest, WeightsMoveTheEtaNotTheCount) {
  std::ostringstream out;
  Progress progress("experiment x", 2, 0, &out);
  progress.set_total_weight(100.0);
  progress.Done(0.0);  // weighs nothing: no estimate yet, however long it took
  EXPECT_NE(out.str().find("50 % (1/2)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("ETA 0m00s"), std::string::npos) << out.str();
}

}  // namespace
}  // namespace g2dp
