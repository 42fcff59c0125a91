// Seeding a run folder from rows run elsewhere (`g2dp experiment run --resume-from`): the
// committed rows of an experiment (experiments/results/<name>.csv.gz), or another machine's
// rows file, become the start of this run, so that a sweep begun in an earlier checkout goes on
// where it stopped instead of starting over. `--rerun` selects rows that are left out of the
// seed, so that they run again (e.g. `suite=tafbw` after that suite was re-imported).
//
// What is copied: the rows of the experiment's variants, suites and modes (so that another
// experiment's rows can seed the runs the two share) not yet in any rows file of the run folder
// (rows.csv or a shard's; the folder's own rows win), their diagnostics (from the file beside the
// source, diagnostics_rows.h), and the source's provenance (<stem>.provenance.json beside it) when
// the folder has none, so the provenance keeps the history of every invocation that ran the rows.
// Nothing in the run folder is removed or rewritten: rows are appended whole, as the runner
// appends them. Seeding holds a lock on <out_dir>/seed.lock, so the shards of one run may each be
// started with the same --resume-from: the first copies the rows, the others find them there.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "experiments/report/experiment_rows.h"

namespace g2dp {

// Rows matching every field given: "suite=tafbw", "variant=IDM,mode=nr". Fields: variant, suite,
// mode, seed, scenario.
class RowSelector {
 public:
  // Throws std::invalid_argument naming the text and the field when it is malformed or unknown.
  static RowSelector Parse(const std::string& text);
  bool Matches(const ExperimentRow& row) const;
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  std::vector<std::pair<std::string, std::string>> fields_;
};

struct SeedSummary {
  size_t copied = 0;         // rows appended to the run folder
  size_t left_to_rerun = 0;  // rows of the source that a selector left out
  size_t already_there = 0;  // rows of the source the folder holds already
  size_t foreign = 0;        // rows of the source that are no job of the experiment
  bool provenance_copied = false;
};

// Whether a row is one of the experiment's jobs (its variant, suite and mode are the
// experiment's); empty: every row is.
using RowBelongs = std::function<bool(const ExperimentRow&)>;

// Appends the rows of `source` (plain or .gz) that belong to the experiment, that no selector of
// `rerun` matches and that `out_dir`/rows.csv lacks, with their diagnostics; see the file
// comment. Throws std::runtime_error naming `source` when it does not exist.
SeedSummary SeedRunFolder(const std::string& out_dir, const std::string& source,
                          const std::vector<RowSelector>& rerun, const RowBelongs& belongs = {});

}  // namespace g2dp
