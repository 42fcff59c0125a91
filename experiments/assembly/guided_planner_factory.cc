// Guided diffusion planners from the named strategy files (see guided_planner_factory.h).
#include "experiments/assembly/guided_planner_factory.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "diffusion/diffusion_planner.h"
#include "guidance/energy_registry.h"
#include "guidance/guidance_strategy.h"

namespace g2dp {
namespace {

// A missing denoiser checkpoint is an input error: name the path and the command that makes it.
void RequireCheckpoint(const std::string& checkpoint, const std::string& model,
                       const ConfigNode& config) {
  namespace fs = std::filesystem;
  if (checkpoint.empty()) return;  // a TorchScript model; its loader names the file
  if (fs::exists(fs::path(checkpoint) / "model.pt") &&
      fs::exists(fs::path(checkpoint) / "model.yaml")) {
    return;
  }
  // A folder with a README but no weights is a training record whose weights are not committed
  // (checkpoints/denoiser_dp_size); one without a README is still being written.
  const fs::path dir(checkpoint);
  const std::string why = !fs::exists(dir) ? ""
                          : fs::exists(dir / "README.md")
                              ? " (the folder holds the training record; its weights are not "
                                "committed)"
                              : " (training may still be running)";
  throw ConfigError(config.source() + ": denoiser checkpoint '" + checkpoint + "' (model '" +
                    model + "') has no model.pt + model.yaml" + why + "; train it with `" +
                    DenoiserTrainCommand(model, checkpoint) +
                    "` or set planner.diffusion.checkpoint");
}

// The guidance hook of one call from the shared planning context: the strategy's options and
// terms were parsed when the planner was built.
class GuidedDiffusionPlanner : public GuidedPlanner {
 public:
  GuidedDiffusionPlanner(std::string name, const ConfigNode& config)
      : name_(std::move(name)), options_(ReadOptions<GuidedPlannerOptions>(config)) {
    EnergyRegistry energies("energy term");
    RegisterBuiltinEnergies(energies);
    GuidanceRegistry strategies("guidance strategy");
    RegisterBuiltinStrategies(strategies);
    const ConfigNode guidance(options_.guidance, config.source(), config.PathOf("guidance"));
    guidance_ = ReadGuidance(guidance, strategies, energies);
    unguided_ = !guidance.Has("strategy") ||
                config_internal::ReadScalar<std::string>(guidance, "strategy") == "none";
    options_.guidance.reset();
    context_ = std::make_shared<PlanningContext>(options_.context, config);
    context_->Require(guidance_->needs(), config.Where("guidance.terms"));
    YAML::Node diffusion = YAML::Clone(options_.diffusion);
    if (!diffusion || diffusion.IsNull()) diffusion = YAML::Node(YAML::NodeType::Map);
    if (!diffusion["checkpoint"] && !diffusion["torchscript"]) {
      diffusion["checkpoint"] = DefaultDenoiserCheckpoint(options_.model);
    }
    const auto diffusion_options = ReadOptions<DiffusionPlannerOptions>(
        ConfigNode(diffusion, config.source(), config.PathOf("diffusion")));
    options_.diffusion.reset();
    RequireCheckpoint(diffusion_options.checkpoint, options_.model, config);
    planner_ = DiffusionPlanner::FromOptions(diffusion_options);
    planner_->SetHookProvider([this](const PlannerInput& input) { return Hook(input); });
    if (options_.diagnostics.enabled) {
      diagnostics_ =
          std::make_unique<OpenLoopDiagnostics>(options_.diagnostics, config.Child("diagnostics"));
    }
  }

  std::string_view name() const override { return name_; }
  void Reset(const Scenario& scenario) override {
    context_->Reset();
    planner_->Reset(scenario);
    if (diagnostics_) diagnostics_->Reset();
  }
  std::map<std::string, double> ScenarioDiagnostics() const override {
    return diagnostics_ ? diagnostics_->Scenario() : std::map<std::string, double>{};
  }
  const DiffusionPlanner& diffusion() const override { return *planner_; }
  std::shared_ptr<PlanningContext> planning_context() const override { return context_; }
  std::vector<Trajectory> LastCandidates(const PlannerInput& input) const override {
    return planner_->LastCandidates(input);
  }

  Trajectory Plan(const PlannerInput& input, PlannerReport* report) override {
    SamplerTrace trace;
    Trajectory before;
    const bool second_call = diagnostics_ && !unguided_;  // unguided: before = the plan itself
    if (second_call) before = PlanUnguided(input);
    if (diagnostics_) planner_->set_trace(&trace);
    Trajectory plan = planner_->Plan(input, report);
    if (diagnostics_) {
      planner_->set_trace(nullptr);
      if (!second_call) before = plan;
      const auto* guidance = dynamic_cast<const EnergyGuidance*>(hook_.get());
      diagnostics_->Record(input, before, plan, guidance ? &guidance->energy() : nullptr, trace,
                           planner_->last_result().guidance_failures);
    }
    hook_.reset();  // the terms' copies of the cost volume go; the context keeps it for a refiner
    if (report != nullptr) {
      std::ostringstream extra;
      extra << " guidance=" << name_ << " cost_volume_ms=" << context_->last_cost_volume_ms()
            << " context_ms=" << context_ms_;
      report->summary += extra.str();
    }
    return plan;
  }

  // The call with the hook off (the call's seed and warm start, so the plan before guidance);
  // the next call still warm-starts from the guided plan.
  Trajectory PlanUnguided(const PlannerInput& input) {
    const Trajectory warm_start = planner_->warm_start_plan();
    planner_->SetHookProvider(nullptr);
    Trajectory plan = planner_->Plan(input, nullptr);
    planner_->SetHookProvider([this](const PlannerInput& in) { return Hook(in); });
    planner_->set_warm_start_plan(warm_start);
    return plan;
  }

  GuidanceSnapshot Snapshot(const PlannerInput& input) override {
    GuidanceSnapshot snapshot;
    snapshot.unguided = PlanUnguided(input);
    snapshot.guided = planner_->Plan(input, nullptr);
    const EnergyContext& context = context_->For(input);
    snapshot.cost_volume = context.cost_volume;
    snapshot.ego_pose = context.ego_pose;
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
    return snapshot;
  }

 private:
  SamplerHook* Hook(const PlannerInput& input) {
    hook_.reset();
    const EnergyContext& context = context_->For(input);
    const auto start = std::chrono::steady_clock::now();
    hook_ = guidance_->Build(context);
    context_ms_ =
        context_->last_context_ms() +
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return hook_.get();
  }

  std::string name_;
  GuidedPlannerOptions options_;
  std::unique_ptr<GuidanceBuilder> guidance_;
  std::shared_ptr<PlanningContext> context_;
  std::unique_ptr<DiffusionPlanner> planner_;
  std::unique_ptr<SamplerHook> hook_;
  std::unique_ptr<OpenLoopDiagnostics> diagnostics_;
  bool unguided_ = false;  // strategy none: the hook never corrects
  double context_ms_ = 0.0;
};

}  // namespace

std::string GuidanceConfigDir() {
  const char* dir = std::getenv("G2DP_GUIDANCE_CONFIG_DIR");
  return dir != nullptr ? dir : "experiments/configs/guidance";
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
  return ConfigNode(MergeYaml(file.yaml(), overrides.yaml()), path + " + planner overrides");
}

std::unique_ptr<GuidedPlanner> MakeGuidedPlanner(const std::string& name,
                                                 const ConfigNode& config) {
  return std::make_unique<GuidedDiffusionPlanner>(name, config);
}

void RegisterGuidedPlanners(PlannerRegistry& registry) {
  namespace fs = std::filesystem;
  const fs::path dir = GuidanceConfigDir();
  if (!fs::is_directory(dir)) return;
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  for (const std::string& planner : names) {
    registry.Register(
        planner, "diffusion planner with the guidance of " + (dir / planner).string() + ".yaml",
        [planner](const ConfigNode& config) {
          return MakeGuidedPlanner(planner, GuidedPlannerConfig(planner, config));
        });
  }
}

}  // namespace g2dp
