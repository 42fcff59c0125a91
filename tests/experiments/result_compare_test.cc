// Ablation tables: paired deltas over the shared scenarios, and bad input.
#include "experiments/report/result_compare.h"

#include <gtest/gtest.h>

namespace g2dp {
namespace {

ResultRow Row(const std::string& id, const std::string& mode, double score, double collisions) {
  ResultRow r;
  r.scenario_id = id;
  r.scenario_type = "t";
  r.mode = mode;
  r.scores.score = score;
  r.scores.no_at_fault_collisions = collisions;
  return r;
}

TEST(ResultCompareTest, DeltasArePairedOverSharedScenarios) {
  const NamedRows none{"None",
                       {Row("a", "nr", 0.5, 1.0), Row("b", "nr", 0.7, 0.0),
                        Row("c", "nr", 0.1, 0.0), Row("a", "r", 0.0, 0.0)}};
  // "c" is missing from Grid, so both rows average a and b only.
  const NamedRows grid{"Grid", {Row("a", "nr", 0.6, 1.0), Row("b", "nr", 0.9, 1.0)}};
  const std::string table = MarkdownComparisonTable({none, grid}, "nr");
  EXPECT_NE(table.find("| None | 2 | 60.00 | 50.00 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| Grid | 2 | 75.00 (+15.00) | 100.00 (+50.00) |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| Variant (nr) | N | score | no_at_fault_collisions |"), std::string::npos);
}

TEST(ResultCompareTest, NothingSharedOrNoVariantIsAnError) {
  const NamedRows a{"A", {Row("a", "nr", 0.5, 1.0)}};
  const NamedRows b{"B", {Row("b", "nr", 0.5, 1.0)}};
  EXPECT_THROW(MarkdownComparisonTable({a, b}, "nr"), std::invalid_argument);
  EXPECT_THROW(MarkdownComparisonTable({a}, "r"), std::invalid_argument);
  EXPECT_THROW(MarkdownComparisonTable({}, "nr"), std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
