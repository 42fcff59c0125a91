// Ablation tables in the paper's format: one row per planner variant, its suite score and every
// metric (mean x 100), each with the difference to the first (baseline) variant.
//
//   | Variant | N | score | no_at_fault_collisions | ... | comfort |
//   | None    | 168 | 54.80 | 80.95 | ... |
//   | Grid    | 168 | 58.10 (+3.30) | 85.12 (+4.17) | ... |
//
// Variants are compared on the same scenarios: only the scenario ids present (for `mode`) in
// every variant are aggregated, so a delta is a paired difference of means.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "experiments/report/result_table.h"

namespace g2dp {

struct NamedRows {
  std::string label;
  std::vector<ResultRow> rows;
};

// Throws std::invalid_argument when no variant is given or the variants share no scenario.
std::string MarkdownComparisonTable(const std::vector<NamedRows>& variants,
                                    const std::string& mode);

}  // namespace g2dp
