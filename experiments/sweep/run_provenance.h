// The provenance an experiment's rows carry (runs/experiments/<name>/provenance.json, committed as
// experiments/results/<name>.provenance.json):
//
//   config, config_hash   the experiment file as resolved (with its shard) and the hash of that
//                         text (core/rng.h's HashString: FNV-1a 64, mixed), so a table can be
//                         traced to the exact file;
//   checkpoints           {path: the same hash of the file's bytes} for every
//                         checkpoints/*/model.pt under the working directory (where the planners
//                         resolve their default weights) and every file or folder named by a
//                         variant's `...checkpoint` override (a folder: its model.pt);
//   runs                  one entry {git_revision, build_type, host, cpu, hardware_threads,
//                         timestamp, command_line, jobs_run, config_hash} per invocation that ran
//                         jobs (config_hash since 2026-12-24), oldest first, so rows that several
//                         builds ran (a resumed run) say which;
//   git_revision, ...     the newest entry of `runs`, at the top level as every result file has.
//
// An invocation that runs no job (a report, `g2dp reproduce` over finished rows) adds no entry.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "experiments/sweep/experiment.h"

namespace g2dp {

// HashString of a file's bytes as 16 hex digits; throws std::runtime_error naming an unreadable
// file.
std::string FileHash(const std::string& path);

// The provenance after an invocation that runs `jobs_run` jobs, given the file's previous content
// (null when there is none) and the experiment's resolved YAML.
nlohmann::json ExperimentProvenance(const Experiment& experiment, const std::string& resolved_yaml,
                                    size_t jobs_run, const nlohmann::json& previous);

// <stem>.provenance.json beside a rows file <stem>.csv(.gz).
std::string ProvenanceBeside(const std::string& rows_path);

// The provenance of a run folder whose shards are merged (`g2dp experiment merge`): the runs of
// provenance.json and of every provenance.shard-K.json, each tagged with its `provenance_file`
// when there are several, oldest first; the newest run at the top level, with the config,
// config_hash and checkpoints of the file it came from. Null when the folder has none; throws
// std::runtime_error naming a file that is not a JSON object.
nlohmann::json MergedProvenance(const std::string& run_dir);

}  // namespace g2dp
