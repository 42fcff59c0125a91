// Guidance strategies as sampler hooks (see guidance_strategy.h).
#include "guidance/guidance_strategy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace g2dp {
namespace {

constexpr int kRow = 4;

}  // namespace

bool GuidanceOptions::IsValid(std::string* error) const {
  if (!(scale >= 0.0) || !std::isfinite(scale)) {
    *error = "scale must be finite and >= 0";
    return false;
  }
  if (window.size() != 2 || window[0] < 0 || window[1] < window[0]) {
    *error = "window must be [first, last] with 0 <= first <= last";
    return false;
  }
  try {
    StringToInjectionForm(injection);
  } catch (const std::invalid_argument& e) {
    *error = e.what();
    return false;
  }
  if (!(max_shift_m >= 0.0)) {
    *error = "max_shift_m must be >= 0 (0: no cap), got " + std::to_string(max_shift_m);
    return false;
  }
  if (!(step_m >= 0.0)) {
    *error = "step_m must be >= 0 (0: the lambda step), got " + std::to_string(step_m);
    return false;
  }
  if (step_m > 0.0 && max_shift_m > 0.0) {
    *error = "step_m and max_shift_m exclude each other (a normalised step has no cap to apply)";
    return false;
  }
  if (inner_steps < 1) {
    *error = "inner_steps must be >= 1";
    return false;
  }
  return true;
}

void NormalisedToTrajectory(const double* rows, int num_poses, double dt, Trajectory* out) {
  out->dt = dt;
  out->start_time = 0.0;
  out->poses.resize(num_poses);
  for (int k = 0; k < num_poses; ++k) {
    const double* r = rows + k * kRow;
    Pose2& pose = out->poses[k];
    pose.x = r[0] * NormalisedState::kStd[0] + NormalisedState::kMean[0];
    pose.y = r[1] * NormalisedState::kStd[1] + NormalisedState::kMean[1];
    pose.heading = std::atan2(r[3] * NormalisedState::kStd[3] + NormalisedState::kMean[3],
                              r[2] * NormalisedState::kStd[2] + NormalisedState::kMean[2]);
  }
}

bool GradientToNormalised(const double* rows, const TrajectoryGradient& grad, int num_poses,
                          double* out) {
  std::fill(out, out + kRow, 0.0);
  bool finite = true;
  for (int k = 1; k < num_poses; ++k) {
    const double* r = rows + k * kRow;
    double* o = out + k * kRow;
    const double c = r[2] * NormalisedState::kStd[2] + NormalisedState::kMean[2];
    const double s = r[3] * NormalisedState::kStd[3] + NormalisedState::kMean[3];
    const double norm2 = c * c + s * s;
    const double dtheta = grad(k, 2);
    o[0] = grad(k, 0) * NormalisedState::kStd[0];
    o[1] = grad(k, 1) * NormalisedState::kStd[1];
    o[2] = dtheta * (-s / norm2) * NormalisedState::kStd[2];
    o[3] = dtheta * (c / norm2) * NormalisedState::kStd[3];
    finite = finite && std::isfinite(o[0]) && std::isfinite(o[1]) && std::isfinite(o[2]) &&
             std::isfinite(o[3]);
  }
  return finite;
}

bool NullGuidance::EnergyGradient(const SamplerStep& step, const double*, double* grad,
                                  double* energies) {
  std::fill(grad, grad + static_cast<size_t>(step.num_samples) * step.num_poses * kRow, 0.0);
  if (energies != nullptr) std::fill(energies, energies + step.num_samples, 0.0);
  return true;
}

EnergyGuidance::EnergyGuidance(std::unique_ptr<EnergyTerm> energy, const GuidanceOptions& options,
                               double dt)
    : energy_(std::move(energy)),
      scale_(options.scale),
      injection_(StringToInjectionForm(options.injection)),
      inner_steps_(options.inner_steps),
      max_shift_m_(options.max_shift_m),
      step_m_(options.step_m),
      dt_(dt) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("guidance: " + error);
  if (!energy_) throw std::invalid_argument("guidance: no energy");
  if (!(dt > 0.0)) throw std::invalid_argument("guidance: trajectory dt must be > 0");
  first_ = options.window[0];
  last_ = options.window[1];
  const auto* sum = dynamic_cast<const WeightedSum*>(energy_.get());
  has_terms_ = sum == nullptr || !sum->empty();
}

bool EnergyGuidance::ActiveAt(const SamplerStep& step) const {
  return has_terms_ && scale_ > 0.0 && step.step >= first_ && step.step <= last_;
}

bool EnergyGuidance::EnergyGradient(const SamplerStep& step, const double* x0_hat, double* grad,
                                    double* energies) {
  const int p = step.num_poses;
  bool ok = true;
  for (int s = 0; s < step.num_samples; ++s) {
    const double* rows = x0_hat + static_cast<size_t>(s) * p * kRow;
    double* out = grad + static_cast<size_t>(s) * p * kRow;
    NormalisedToTrajectory(rows, p, dt_, &trajectory_);
    double value = 0.0;
    const bool sample_ok = energy_->Evaluate(trajectory_, &value, &gradient_) &&
                           GradientToNormalised(rows, gradient_, p, out);
    if (!sample_ok) {
      std::fill(out, out + p * kRow, 0.0);
      ok = false;
    }
    if (energies != nullptr) energies[s] = value;
  }
  return ok;
}

namespace {

class NullGuidanceBuilder : public GuidanceBuilder {
 public:
  ContextNeeds needs() const override { return {}; }
  std::unique_ptr<SamplerHook> Build(const EnergyContext&) const override {
    return std::make_unique<NullGuidance>();
  }
};

class WeightedSumGuidanceBuilder : public GuidanceBuilder {
 public:
  WeightedSumGuidanceBuilder(GuidanceOptions options, std::vector<EnergyTermSpec> terms)
      : options_(std::move(options)), terms_(std::move(terms)) {}
  ContextNeeds needs() const override { return NeedsOf(terms_); }
  std::unique_ptr<SamplerHook> Build(const EnergyContext& context) const override {
    return std::make_unique<EnergyGuidance>(BuildWeightedSum(context, terms_), options_,
                                            context.dt);
  }

 private:
  GuidanceOptions options_;
  std::vector<EnergyTermSpec> terms_;
};

}  // namespace

void RegisterBuiltinStrategies(GuidanceRegistry& registry) {
  registry.Register("none", "unguided sampling (never active)",
                    [](const ConfigNode& node, const EnergyRegistry&) {
                      ReadOptions<GuidanceOptions>(node);
                      return std::unique_ptr<GuidanceBuilder>(new NullGuidanceBuilder());
                    });
  registry.Register("weighted_sum",
                    "lambda * grad of a weighted sum of energy terms inside a step window",
                    [](const ConfigNode& node, const EnergyRegistry& energies) {
                      GuidanceOptions options = ReadOptions<GuidanceOptions>(node);
                      const ConfigNode terms(options.terms, node.source(), node.PathOf("terms"));
                      std::vector<EnergyTermSpec> specs = ReadEnergyTermSpecs(terms, energies);
                      options.terms.reset();  // parsed; the builder keeps no YAML
                      return std::unique_ptr<GuidanceBuilder>(
                          new WeightedSumGuidanceBuilder(std::move(options), std::move(specs)));
                    });
}

std::unique_ptr<GuidanceBuilder> ReadGuidance(const ConfigNode& node,
                                              const GuidanceRegistry& strategies,
                                              const EnergyRegistry& energies) {
  const std::string strategy =
      node.Has("strategy") ? config_internal::ReadScalar<std::string>(node, "strategy") : "none";
  if (!strategies.Contains(strategy)) {
    throw ConfigError(node.Where("strategy") + " names an unknown guidance strategy '" + strategy +
                      "'" + DidYouMean(strategy, strategies.Names()) +
                      "; known: " + JoinNames(strategies.Names()));
  }
  return strategies.Create(strategy, node, energies);
}

}  // namespace g2dp
