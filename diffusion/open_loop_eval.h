// Open-loop accuracy of a denoiser: how far its sampled plan lies from the expert's future on
// logged frames, with no simulator or tracker in between (the validation ADE / FDE of training,
// and `g2dp eval denoiser`).
//
// For a sample (scenario, frame) the denoiser is conditioned on the expert input at the frame
// (ExpertInputAt), one unguided plan is sampled with the seed DeriveSeed(seed, scenario id,
// frame), and its displacement at future pose k = 1 .. P is d_k = || p_k - e_k ||, with p_k the
// plan's and e_k the expert's position in the ego frame of the input. At a horizon of H poses,
// ADE_H = (1/H) sum_{k<=H} d_k and FDE_H = d_H.
#pragma once

#include <cstdint>
#include <vector>

#include "core/scenario.h"
#include "diffusion/denoiser.h"
#include "diffusion/dpm_solver.h"

namespace g2dp {

struct LoggedFrame {
  int scenario = 0;  // index into the scenarios
  int frame = 0;
};

// Every frame of every scenario with `future_poses` expert poses after it (SampleFrames), thinned
// to at most `max_samples` (0 = all) evenly spread ones: the i-th kept is all[i * n / max_samples].
std::vector<LoggedFrame> EvenlySpreadFrames(const std::vector<Scenario>& scenarios,
                                            int future_poses, int max_samples);

// d_k for every frame: one row of `denoiser.feature_options().future_poses` displacements (m) per
// frame, in the frames' order. Each frame needs that many expert poses after it.
std::vector<std::vector<double>> PlanDisplacements(SceneDenoiser& denoiser,
                                                   const DpmSolverOptions& sampler,
                                                   const std::vector<Scenario>& scenarios,
                                                   const std::vector<LoggedFrame>& frames,
                                                   std::uint64_t seed);

// ADE_H and FDE_H of one row of displacements (1 <= H <= row size).
double AverageDisplacement(const std::vector<double>& displacements, int horizon);
double FinalDisplacement(const std::vector<double>& displacements, int horizon);

}  // namespace g2dp
