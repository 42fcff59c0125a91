// Tables of open-loop accuracy (diffusion/open_loop_eval.h) for denoisers evaluated on the same
// logged frames: per model and horizon h, ADE_h and FDE_h in metres with 95 % bootstrap intervals
// over the frames, and each model's paired delta to the first one (the per-frame differences
// resampled, statistics.h), marked * where the interval excludes 0. A horizon longer than a
// model's plan is shown as "-".
#pragma once

#include <string>
#include <vector>

#include "experiments/report/statistics.h"

namespace g2dp {

struct OpenLoopModel {
  std::string label;
  // d_k (m) at future poses k = 1 .. P, one row per frame; every model has the same frames.
  std::vector<std::vector<double>> displacements;
};

// The number of poses in a horizon of `horizon_s` seconds at `pose_dt` s per pose. Throws
// std::invalid_argument naming the horizon when it is not a positive whole number of poses.
int HorizonPoses(double horizon_s, double pose_dt = 0.1);

// Horizons in seconds at `pose_dt` s per pose; each must be a whole number of poses. Throws
// std::invalid_argument naming the model or horizon when the frames differ in number or a
// horizon is not a positive whole number of poses.
std::string OpenLoopTable(const std::vector<OpenLoopModel>& models,
                          const std::vector<double>& horizons_s, double pose_dt = 0.1,
                          const BootstrapOptions& bootstrap = {});

}  // namespace g2dp
