// `g2dp eval compare DIR... [--labels A,B,...] [--mode nr]`: the ablation table of
// result_compare.h from the results.csv of several `g2dp simulate` output folders, the first
// being the baseline, e.g.
//
//   g2dp eval compare runs/hard_unguided runs/hard_sparse_oracle runs/hard_grid
//       --labels None,"Sparse (Oracle)",Grid --mode nr        (one command line)
#include <iostream>
#include <memory>
#include <stdexcept>

#include "experiments/cli/commands.h"
#include "experiments/report/result_compare.h"

namespace g2dp {
namespace {

struct CompareArgs {
  std::vector<std::string> dirs;
  std::vector<std::string> labels;
  std::string mode = "nr";
};

void RunCompare(const CompareArgs& args) {
  if (!args.labels.empty() && args.labels.size() != args.dirs.size()) {
    throw std::invalid_argument("eval compare: " + std::to_string(args.labels.size()) +
                                " labels for " + std::to_string(args.dirs.size()) + " folders");
  }
  std::vector<NamedRows> variants;
  for (size_t i = 0; i < args.dirs.size(); ++i) {
    const std::string csv = args.dirs[i] + "/results.csv";
    NamedRows v{args.labels.empty() ? args.dirs[i] : args.labels[i], ReadResultCsv(csv)};
    if (v.rows.empty()) throw std::runtime_error("eval compare: no result rows in '" + csv + "'");
    variants.push_back(std::move(v));
  }
  std::cout << MarkdownComparisonTable(variants, args.mode);
}

}  // namespace

void AddEvalCompareCommand(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "eval", "Evaluate components and planners");
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = group->add_subcommand(
      "compare", "Ablation table: score and metrics of simulate folders, deltas to the first");
  cmd->add_option("dirs", args->dirs, "g2dp simulate output folders (the first is the baseline)")
      ->required();
  cmd->add_option("--labels", args->labels, "row labels, one per folder")->delimiter(',');
  cmd->add_option("--mode", args->mode, "nr or r")->check(CLI::IsMember({"nr", "r"}));
  cmd->callback([args] { RunCompare(*args); });
}

}  // namespace g2dp
