#include "diffusion/open_loop_eval.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/rng.h"
#include "diffusion/expert_samples.h"
#include "diffusion/features.h"
#include "guidance/sampler_hook.h"

namespace g2dp {

std::vector<LoggedFrame> EvenlySpreadFrames(const std::vector<Scenario>& scenarios,
                                            int future_poses, int max_samples) {
  std::vector<LoggedFrame> all;
  for (int s = 0; s < static_cast<int>(scenarios.size()); ++s) {
    for (int f : SampleFrames(scenarios[s], future_poses)) all.push_back({s, f});
  }
  if (max_samples <= 0 || static_cast<size_t>(max_samples) >= all.size()) return all;
  std::vector<LoggedFrame> kept;
  for (size_t i = 0; i < static_cast<size_t>(max_samples); ++i) {
    kept.push_back(all[i * all.size() / max_samples]);
  }
  return kept;
}

std::vector<std::vector<double>> PlanDisplacements(SceneDenoiser& denoiser,
                                                   const DpmSolverOptions& sampler_options,
                                                   const std::vector<Scenario>& scenarios,
                                                   const std::vector<LoggedFrame>& frames,
                                                   std::uint64_t seed) {
  const FeatureOptions& f = denoiser.feature_options();
  FeatureBuilder features(f);
  DpmSolverSampler sampler(sampler_options);
  PlannerInput input;
  SampleResult result;
  std::vector<std::vector<double>> rows;
  rows.reserve(frames.size());
  for (const LoggedFrame& ref : frames) {
    const Scenario& scenario = scenarios.at(ref.scenario);
    if (ref.frame + f.future_poses >= static_cast<int>(scenario.expert_log.size())) {
      throw std::invalid_argument("PlanDisplacements: " + scenario.id + " frame " +
                                  std::to_string(ref.frame) + " has fewer than " +
                                  std::to_string(f.future_poses) + " expert poses after it");
    }
    ExpertInputAt(scenario, ref.frame, f.history_frames, &input);
    denoiser.Condition(features.Build(input));
    SampleRequest request;
    request.num_poses = f.num_poses();
    request.seed = DeriveSeed(seed, scenario.id, ref.frame);
    sampler.Sample(denoiser, request, nullptr, &result);
    const EgoCentricStates expert =
        ExpertFuture(scenario, ref.frame, f.future_poses).ToEgoCentric(input.ego.pose);
    std::vector<double> row(f.future_poses);
    for (int p = 1; p < f.num_poses(); ++p) {
      const double x = result.x0[p * 4] * NormalisedState::kStd[0] + NormalisedState::kMean[0];
      const double y = result.x0[p * 4 + 1] * NormalisedState::kStd[1];
      row[p - 1] = std::hypot(x - expert(p, 0), y - expert(p, 1));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

double AverageDisplacement(const std::vector<double>& displacements, int horizon) {
  if (horizon < 1 || horizon > static_cast<int>(displacements.size())) {
    throw std::invalid_argument("AverageDisplacement: horizon " + std::to_string(horizon) +
                                " outside 1.." + std::to_string(displacements.size()));
  }
  double sum = 0.0;
  for (int k = 0; k < horizon; ++k) sum += displacements[k];
  return sum / horizon;
}

double FinalDisplacement(const std::vector<double>& displacements, int horizon) {
  if (horizon < 1 || horizon > static_cast<int>(displacements.size())) {
    throw std::invalid_argument("FinalDisplacement: horizon " + std::to_string(horizon) +
                                " outside 1.." + std::to_string(displacements.size()));
  }
  return displacements[horizon - 1];
}

}  // namespace g2dp
