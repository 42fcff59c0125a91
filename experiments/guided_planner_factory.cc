// Guided diffusion planners from the named strategy files (see guided_planner_factory.h).
#include "experiments/guided_planner_factory.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "diffusion/diffusion_planner.h"
#include "experiments/energy_context_factory.h"
#include "guidance/energy_registry.h"
#include "guidance/guidance_strategy.h"
#include "occupancy/occupancy_predictor.h"

namespace g2dp {
namespace {

const char* const kGuidedPlanners[] = {"unguided", "grid", "grid_dagger", "sparse_oracle",
                                       "sparse_predicted"};

// base <- overlay, maps merged key by key, anything else replaced.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& overlay) {
  if (!overlay || overlay.IsNull()) return YAML::Clone(base);
  if (!base || !base.IsMap() || !overlay.IsMap()) return YAML::Clone(overlay);
  YAML::Node merged = YAML::Clone(base);
  for (const auto& entry : overlay) {
    const std::string key = entry.first.as<std::string>();
    merged[key] = Merge(base[key], entry.second);
  }
  return merged;
}

std::string GuidanceConfigDir() {
  const char* dir = std::getenv("G2DP_GUIDANCE_CONFIG_DIR");
  return dir != nullptr ? dir : "experiments/configs/guidance";
}

// A missing denoiser checkpoint is an input error: name the path and the command that makes it.
void RequireCheckpoint(const std::string& checkpoint, const std::string& model,
                       const ConfigNode& config) {
  namespace fs = std::filesystem;
  if (checkpoint.empty()) return;  // a TorchScript model; its loader names the file
  if (fs::exists(fs::path(checkpoint) / "model.pt") &&
      fs::exists(fs::path(checkpoint) / "model.yaml")) {
    return;
  }
  throw ConfigError(config.source() + ": denoiser checkpoint '" + checkpoint + "' (model '" +
                    model + "') has no model.pt + model.yaml" +
                    (fs::exists(checkpoint) ? " (training may still be running)" : "") +
                    "; train it with `" + DenoiserTrainCommand(model, checkpoint) +
                    "` or set planner.diffusion.checkpoint");
}

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

class GuidedDiffusionPlanner : public GuidedPlanner {
 public:
  GuidedDiffusionPlanner(std::string name, const ConfigNode& config)
      : name_(std::move(name)),
        energies_("energy term"),
        strategies_("guidance strategy"),
        options_(ReadOptions<GuidedPlannerOptions>(config)) {
    RegisterBuiltinEnergies(energies_);
    RegisterBuiltinStrategies(strategies_, energies_);
    guidance_node_ = ConfigNode(options_.guidance, config.source(), config.PathOf("guidance"));
    const GuidanceOptions guidance = ReadGuidanceOptions(guidance_node_, strategies_, energies_);
    context_options_ = guidance.context;
    const auto specs = ReadEnergyTermSpecs(
        ConfigNode(guidance.terms, config.source(), guidance_node_.PathOf("terms")), energies_);
    uses_oracle_ = TermsNeedOracle(specs);
    if (TermsNeedCostVolume(specs)) {
      if (options_.occupancy == "none") {
        throw ConfigError(config.Where("occupancy") +
                          " is none, but the grid term needs a cost volume (set a predictor)");
      }
      predictor_ = MakeOccupancyPredictor(options_.occupancy,
                                          ConfigNode(options_.occupancy_options, config.source(),
                                                     config.PathOf("occupancy_options")));
      builder_ = std::make_unique<CostVolumeBuilder>(predictor_.get(), options_.cost_volume);
    }
    YAML::Node diffusion = YAML::Clone(options_.diffusion);
    if (!diffusion || diffusion.IsNull()) diffusion = YAML::Node(YAML::NodeType::Map);
    if (!diffusion["checkpoint"] && !diffusion["torchscript"]) {
      diffusion["checkpoint"] = DefaultDenoiserCheckpoint(options_.model);
    }
    const auto diffusion_options = ReadOptions<DiffusionPlannerOptions>(
        ConfigNode(diffusion, config.source(), config.PathOf("diffusion")));
    RequireCheckpoint(diffusion_options.checkpoint, options_.model, config);
    planner_ = DiffusionPlanner::FromOptions(diffusion_options);
    planner_->SetHookProvider([this](const PlannerInput& input) { return Hook(input); });
  }

  std::string_view name() const override { return name_; }
  void Reset(const Scenario& scenario) override { planner_->Reset(scenario); }
  const DiffusionPlanner& diffusion() const override { return *planner_; }

  Trajectory Plan(const PlannerInput& input, PlannerReport* report) override {
    Trajectory plan = planner_->Plan(input, report);
    hook_.reset();  // releases the cost volume, so the builder reuses its buffers next call
    if (report != nullptr) {
      std::ostringstream extra;
      extra << " guidance=" << name_ << " cost_volume_ms=" << cost_volume_ms_
            << " context_ms=" << context_ms_;
      report->summary += extra.str();
    }
    return plan;
  }

  GuidanceSnapshot Snapshot(const PlannerInput& input) override {
    GuidanceSnapshot snapshot;
    planner_->SetHookProvider(nullptr);
    snapshot.unguided = planner_->Plan(input, nullptr);
    planner_->SetHookProvider([this](const PlannerInput& in) { return Hook(in); });
    keep_context_ = true;
    snapshot.guided = planner_->Plan(input, nullptr);
    keep_context_ = false;
    snapshot.cost_volume = kept_context_.cost_volume;
    snapshot.ego_pose = kept_context_.ego_pose;
    const auto* guidance = dynamic_cast<const EnergyGuidance*>(hook_.get());
    if (guidance == nullptr) {
      snapshot.guided_energy = snapshot.unguided_energy = std::nan("");
    } else {
      guidance->energy().Evaluate(snapshot.guided.InFrame(snapshot.ego_pose),
                                  &snapshot.guided_energy, nullptr);
      guidance->energy().Evaluate(snapshot.unguided.InFrame(snapshot.ego_pose),
                                  &snapshot.unguided_energy, &snapshot.unguided_gradient);
    }
    hook_.reset();
    kept_context_ = EnergyContext();
    return snapshot;
  }

 private:
  SamplerHook* Hook(const PlannerInput& input) {
    hook_.reset();
    auto start = std::chrono::steady_clock::now();
    std::shared_ptr<const CostVolume> volume = builder_ ? builder_->Build(input) : nullptr;
    cost_volume_ms_ = MsSince(start);
    start = std::chrono::steady_clock::now();
    PlannerInput honest = input;
    if (!uses_oracle_) honest.scenario = nullptr;  // only sparse_oracle may read the log
    const EnergyContext context = MakeEnergyContext(honest, std::move(volume), options_.horizon,
                                                    options_.dt, context_options_);
    hook_ = MakeGuidance(strategies_, context, guidance_node_);
    if (keep_context_) kept_context_ = context;  // otherwise the builder reuses the volume
    context_ms_ = MsSince(start);
    return hook_.get();
  }

  std::string name_;
  EnergyRegistry energies_;
  GuidanceRegistry strategies_;
  GuidedPlannerOptions options_;
  ConfigNode guidance_node_;
  EnergyContextOptions context_options_;
  bool uses_oracle_ = false;
  std::unique_ptr<OccupancyPredictor> predictor_;
  std::unique_ptr<CostVolumeBuilder> builder_;
  std::unique_ptr<DiffusionPlanner> planner_;
  std::unique_ptr<SamplerHook> hook_;
  double cost_volume_ms_ = 0.0, context_ms_ = 0.0;
  bool keep_context_ = false;  // Snapshot: keep the call's context (and so its cost volume)
  EnergyContext kept_context_;
};

}  // namespace

bool GuidedPlannerOptions::IsValid(std::string* error) const {
  if (horizon < 1 || !(dt > 0.0)) {
    *error = "horizon must be >= 1 and dt > 0";
    return false;
  }
  return cost_volume.IsValid(error);
}

std::string DefaultDenoiserCheckpoint(const std::string& model) {
  return "checkpoints/denoiser_" + model;
}

std::string DenoiserTrainCommand(const std::string& model, const std::string& checkpoint) {
  const std::string config = model == "g2dp" ? "experiments/configs/denoiser.yaml"
                                             : "experiments/configs/denoiser_" + model + ".yaml";
  std::string command = "g2dp train denoiser --config " + config;
  if (checkpoint != DefaultDenoiserCheckpoint(model)) command += " output_dir=" + checkpoint;
  return command;
}

ConfigNode GuidedPlannerConfig(const std::string& name, const ConfigNode& overrides) {
  const std::string path = GuidanceConfigDir() + "/" + name + ".yaml";
  if (!std::filesystem::exists(path)) {
    throw ConfigError("guided planner '" + name + "': no strategy file " + path +
                      " (run from the repository root or set G2DP_GUIDANCE_CONFIG_DIR)");
  }
  const ConfigNode file = ConfigNode::FromFile(path);
  return ConfigNode(Merge(file.yaml(), overrides.yaml()), path + " + planner overrides");
}

std::unique_ptr<GuidedPlanner> MakeGuidedPlanner(const std::string& name,
                                                 const ConfigNode& config) {
  return std::make_unique<GuidedDiffusionPlanner>(name, config);
}

void RegisterGuidedPlanners(PlannerRegistry& registry) {
  for (const char* name : kGuidedPlanners) {
    const std::string planner = name;
    registry.Register(
        planner,
        "diffusion planner with the guidance of experiments/configs/guidance/" + planner + ".yaml",
        [planner](const ConfigNode& config) {
          return MakeGuidedPlanner(planner, GuidedPlannerConfig(planner, config));
        });
  }
}

}  // namespace g2dp
