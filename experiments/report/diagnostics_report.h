// The open-loop diagnostics table of an experiment (experiments/assembly/open_loop_diagnostics.h),
// one per (suite, mode) of its rows:
//
//   | diagnostic | <variant> ... |
//   | calls | 150.0 | ...                                  mean over the variant's scenarios
//   | oracle_overlap_3s_before | 0.0210 | ...
//   | oracle_overlap_3s_after | 0.0150 (-0.0060 [-0.0090, -0.0030] *) | ...
//
// An *_after row also shows the paired change against its *_before row over the scenarios that
// have both (bootstrap interval, statistics.h; " *" when it excludes 0); any other row (but
// *_before and the call count), given a baseline variant, the paired change from the baseline's
// value over the scenarios both have. Values are not scaled.
#pragma once

#include <string>
#include <vector>

#include "experiments/report/diagnostics_rows.h"
#include "experiments/report/experiment_report.h"

namespace g2dp {

// Empty when no row has diagnostics. The (suite, mode) tables follow ReportSuiteModes(options);
// options.bootstrap gives the intervals.
std::string DiagnosticsReport(const std::vector<ExperimentRow>& rows,
                              const DiagnosticsByKey& diagnostics,
                              const std::vector<std::string>& order,
                              const ReportOptions& options = {}, const std::string& baseline = "");

}  // namespace g2dp
