// `g2dp eval occupancy --suite PATH`: per-horizon (1 s, 2 s, 3 s) IoU at 0.5, average precision
// and Brier score of the occupancy predictors against the rasterised logged futures
// (occupancy/occupancy_metrics.h), on frames every --frame-stride frames with a full horizon.
// All predictors share one grid: the U-Net checkpoint's when it is evaluated, else the default.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/provenance.h"
#include "experiments/cli/commands.h"
#include "occupancy/log_input.h"
#include "occupancy/occupancy_metrics.h"
#include "occupancy/occupancy_predictor.h"
#include "occupancy/occupancy_training.h"
#include "occupancy/oracle_predictor.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

struct EvalOccupancyArgs {
  std::string suite;
  std::vector<std::string> predictors = {"oracle", "constant_velocity", "unet"};
  std::string checkpoint = "checkpoints/occupancy_unet";
  int frame_stride = 10;
  int max_scenarios = 0;
  std::string out;
};

// The grid of the evaluation: the checkpoint's when the U-Net is evaluated and present.
OccupancyModelConfig EvaluationModel(const EvalOccupancyArgs& args, bool with_unet) {
  const std::filesystem::path config = std::filesystem::path(args.checkpoint) / "config.yaml";
  if (with_unet && std::filesystem::exists(config)) {
    return ReadOptions<OccupancyTrainConfig>(ConfigNode::FromFile(config.string())).model;
  }
  return OccupancyModelConfig{};
}

ConfigNode PredictorNode(const std::string& name, const OccupancyModelConfig& model,
                         const EvalOccupancyArgs& args) {
  YAML::Node node(YAML::NodeType::Map);
  if (name == "unet") {
    node["checkpoint"] = args.checkpoint;
  } else {
    OccupancyGridOptions grid;
    grid.grid = model.raster.grid;
    grid.num_slices = model.num_slices;
    grid.slice_dt = model.slice_dt;
    node["grid"] = WriteOptions(grid);
  }
  return ConfigNode(node, "eval occupancy (" + name + ")");
}

void RunEvalOccupancy(const EvalOccupancyArgs& args) {
  bool with_unet = false;
  for (const std::string& p : args.predictors) with_unet |= p == "unet";
  const OccupancyModelConfig model = EvaluationModel(args, with_unet);
  OccupancyPredictorRegistry registry("occupancy predictor");
  RegisterBuiltinOccupancyPredictors(registry);
  std::vector<std::unique_ptr<OccupancyPredictor>> predictors;
  for (const std::string& name : args.predictors) {
    predictors.push_back(registry.Create(name, PredictorNode(name, model, args)));
  }
  const std::string suite = ResolveSuitePath(args.suite);
  const std::vector<Scenario> scenarios = LoadSuite(suite, args.max_scenarios);
  const std::vector<OccupancySampleRef> refs =
      EnumerateOccupancySamples(scenarios, model, args.frame_stride);
  if (refs.empty())
    throw std::runtime_error("eval occupancy: no frames with a full horizon in " + args.suite);
  const std::vector<int> horizons = EvaluationHorizons(model.num_slices, model.slice_dt);
  std::vector<OccupancyMetrics> metrics(predictors.size(),
                                        OccupancyMetrics(horizons, model.slice_dt));
  std::vector<double> seconds(predictors.size(), 0.0);
  const GridSpec& g = model.raster.grid;
  std::vector<float> label(static_cast<size_t>(model.num_slices) * g.cells());
  std::vector<float> prediction;
  const int history = (model.raster.history_frames - 1) * model.raster.history_stride + 1;
  std::cout << "evaluating " << predictors.size() << " predictors on " << refs.size()
            << " frames of " << scenarios.size() << " scenarios\n";
  for (size_t n = 0; n < refs.size(); ++n) {
    const Scenario& scenario = scenarios[refs[n].scenario];
    const PlannerInput input = LogPlannerInput(scenario, refs[n].frame, history);
    std::fill(label.begin(), label.end(), 0.0f);
    for (int tau = 1; tau <= model.num_slices; ++tau) {
      const int f =
          refs[n].frame + static_cast<int>(std::lround(tau * model.slice_dt / scenario.dt));
      RasterizeAgentsAtFrame(scenario, f, input.ego.pose, g, true,
                             label.data() + (tau - 1) * g.cells());
    }
    for (size_t p = 0; p < predictors.size(); ++p) {
      const auto start = std::chrono::steady_clock::now();
      predictors[p]->Predict(input, &prediction);
      seconds[p] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      metrics[p].Add(prediction.data(), label.data(), model.num_slices, g.cells());
    }
    if ((n + 1) % 50 == 0)
      std::cout << "  " << n + 1 << "/" << refs.size() << " frames\n" << std::flush;
  }
  nlohmann::json rows = nlohmann::json::array();
  std::cout << std::left << std::setw(20) << "predictor" << std::setw(8) << "t (s)" << std::setw(10)
            << "IoU@0.5" << std::setw(10) << "AP" << std::setw(10) << "Brier"
            << "ms/frame\n";
  for (size_t p = 0; p < predictors.size(); ++p) {
    for (const HorizonMetrics& h : metrics[p].Compute()) {
      std::cout << std::left << std::setw(20) << args.predictors[p] << std::setw(8) << h.time
                << std::fixed << std::setprecision(4) << std::setw(10) << h.iou << std::setw(10)
                << h.average_precision << std::setw(10) << h.brier << std::setprecision(1)
                << 1000.0 * seconds[p] / refs.size() << std::defaultfloat << std::setprecision(6)
                << "\n";
      rows.push_back({{"predictor", args.predictors[p]},
                      {"tau", h.tau},
                      {"time_s", h.time},
                      {"iou", h.iou},
                      {"average_precision", h.average_precision},
                      {"brier", h.brier},
                      {"positives", h.positives},
                      {"cells", h.cells},
                      {"ms_per_frame", 1000.0 * seconds[p] / refs.size()}});
    }
  }
  if (!args.out.empty()) {
    nlohmann::json result =
        ProvenanceJson(CurrentProvenance("g2dp eval occupancy"), YAML::Dump(WriteOptions(model)));
    result["suite"] = suite;
    result["frames"] = refs.size();
    result["rows"] = rows;
    const std::filesystem::path out(args.out);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    std::ofstream file(out);
    file << result.dump(2) << "\n";
    if (!file) throw std::runtime_error("eval occupancy: cannot write '" + args.out + "'");
    std::cout << "wrote " << args.out << "\n";
  }
}

}  // namespace

void AddEvalOccupancyCommand(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "eval", "Evaluate components and planners");
  CLI::App* cmd = group->add_subcommand(
      "occupancy", "IoU@0.5, average precision and Brier score of occupancy predictors");
  auto args = std::make_shared<EvalOccupancyArgs>();
  cmd->add_option("--suite", args->suite, "suite folder or index file, or a name under data/suites")
      ->required();
  cmd->add_option("--predictors", args->predictors, "predictors to evaluate")->delimiter(',');
  cmd->add_option("--checkpoint", args->checkpoint, "U-Net checkpoint folder");
  cmd->add_option("--frame-stride", args->frame_stride, "scenario frames between evaluated frames");
  cmd->add_option("--max-scenarios", args->max_scenarios, "at most this many scenarios (0 = all)");
  cmd->add_option("--out", args->out, "JSON file for the result rows (with provenance)");
  cmd->callback([args] { RunEvalOccupancy(*args); });
}

}  // namespace g2dp
