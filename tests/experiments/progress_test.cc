// Progress lines in log mode: one per finished tenth, and one whenever the interval passed.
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

}  // namespace
}  // namespace g2dp
