// `g2dp eval denoiser --checkpoint [LABEL=]DIR ... --suite val`: the open-loop accuracy of
// denoiser checkpoints on the same logged frames (diffusion/open_loop_eval.h): ADE and FDE at
// each horizon with bootstrap intervals, and each model's paired delta to the first
// (experiments/report/open_loop_report.h). The frames are those with enough expert future for the
// longest plan among the models, so models of different horizons are compared on one set.
#include <torch/torch.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/blas_threads.h"
#include "diffusion/denoiser_trainer.h"
#include "diffusion/network_denoiser.h"
#include "diffusion/open_loop_eval.h"
#include "experiments/cli/commands.h"
#include "experiments/report/open_loop_report.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

struct EvalDenoiserArgs {
  std::vector<std::string> checkpoints;
  std::string suite = "val";
  int max_samples = 512;
  std::vector<double> horizons_s = {1.0, 2.0, 3.0};
  int seed = 3407;
  std::string out;
};

struct LabelledCheckpoint {
  std::string label, dir;
};

// "LABEL=DIR", or "DIR" labelled by its folder name.
LabelledCheckpoint ParseCheckpoint(const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq != std::string::npos) return {arg.substr(0, eq), arg.substr(eq + 1)};
  return {std::filesystem::path(arg).filename().string(), arg};
}

std::string ParameterLabel(int64_t parameters) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << parameters / 1e6 << " M";
  return out.str();
}

void WriteFrameCsv(const std::string& path, const std::vector<OpenLoopModel>& models,
                   const std::vector<Scenario>& scenarios, const std::vector<LoggedFrame>& frames,
                   const std::vector<double>& horizons_s) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("eval denoiser: cannot write " + path);
  out << "model,scenario_id,frame,horizon_s,ade,fde\n";
  for (const OpenLoopModel& m : models) {
    for (size_t i = 0; i < frames.size(); ++i) {
      const std::vector<double>& row = m.displacements[i];
      for (double h : horizons_s) {
        const int poses = HorizonPoses(h);
        if (poses > static_cast<int>(row.size())) continue;
        out << m.label << "," << scenarios[frames[i].scenario].id << "," << frames[i].frame << ","
            << h << "," << AverageDisplacement(row, poses) << "," << FinalDisplacement(row, poses)
            << "\n";
      }
    }
  }
}

void RunEvalDenoiser(const EvalDenoiserArgs& args) {
  torch::set_num_threads(1);
  SetBlasThreads(1);
  torch::NoGradGuard no_grad;
  std::vector<LabelledCheckpoint> checkpoints;
  std::vector<std::unique_ptr<NetworkDenoiser>> denoisers;
  int longest = 0;
  for (const std::string& arg : args.checkpoints) {
    checkpoints.push_back(ParseCheckpoint(arg));
    denoisers.push_back(
        std::make_unique<NetworkDenoiser>(LoadDenoiserCheckpoint(checkpoints.back().dir)));
    denoisers.back()->net()->eval();
    longest = std::max(longest, denoisers.back()->feature_options().future_poses);
  }
  const std::vector<Scenario> scenarios = DenoiserTrainer::LoadSuite(ResolveSuitePath(args.suite));
  const std::vector<LoggedFrame> frames = EvenlySpreadFrames(scenarios, longest, args.max_samples);
  if (frames.empty()) {
    throw std::runtime_error("eval denoiser: no frame of " + args.suite + " has " +
                             std::to_string(longest) + " expert poses after it");
  }
  std::cerr << "eval denoiser: " << frames.size() << " frames of " << args.suite << " with "
            << longest << " poses of expert future\n";
  std::vector<OpenLoopModel> models;
  for (size_t i = 0; i < denoisers.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    models.push_back(
        {checkpoints[i].label + " (" + ParameterLabel(denoisers[i]->net()->NumParameters()) + ")",
         PlanDisplacements(*denoisers[i], DpmSolverOptions{}, scenarios, frames,
                           static_cast<std::uint64_t>(args.seed))});
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "  " << checkpoints[i].label << ": " << std::fixed << std::setprecision(1)
              << 1000.0 * s / frames.size() << " ms per plan\n";
  }
  std::cout << OpenLoopTable(models, args.horizons_s);
  if (!args.out.empty()) WriteFrameCsv(args.out, models, scenarios, frames, args.horizons_s);
}

}  // namespace

void AddEvalDenoiserCommand(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "eval", "Evaluate components and planners");
  CLI::App* cmd = group->add_subcommand(
      "denoiser", "Open-loop ADE / FDE of denoiser checkpoints on the same logged frames");
  auto args = std::make_shared<EvalDenoiserArgs>();
  cmd->add_option("--checkpoint", args->checkpoints,
                  "[LABEL=]DIR of a checkpoint (model.pt, model.yaml); the first is the baseline")
      ->required();
  cmd->add_option("--suite", args->suite, "suite folder, index, or name under data/suites")
      ->capture_default_str();
  cmd->add_option("--max-samples", args->max_samples, "frames, evenly spread (0 = all)")
      ->capture_default_str();
  cmd->add_option("--horizons", args->horizons_s, "horizons in seconds (whole 0.1 s poses)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "sampling seed, per frame DeriveSeed(seed, id, frame)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "CSV of per-frame ADE / FDE per model and horizon");
  cmd->callback([args] { RunEvalDenoiser(*args); });
}

}  // namespace g2dp
