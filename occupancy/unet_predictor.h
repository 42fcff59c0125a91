// `unet`: the learned occupancy predictor (paper section III.B). It rasterises (P, M) with the
// BevRasterizer settings the checkpoint was trained with and returns sigmoid(UNet(P, M)); a
// cv_prior checkpoint also runs the constant_velocity predictor (CvPriorOptions) for its input
// planes and returns sigmoid(UNet(P, M, p_cv)) (see unet_model.h).
//
// A checkpoint is a folder written by `g2dp train occupancy`: config.yaml (OccupancyTrainConfig,
// occupancy/occupancy_training.h) and model.pt (the weights), beside metrics.json and
// loss_curve.csv. Torch stays in unet_model.h.
#pragma once

#include <memory>
#include <string>

#include "occupancy/occupancy_predictor.h"

namespace g2dp {

struct UNetPredictorOptions {
  std::string checkpoint = "checkpoints/occupancy_unet";
  int threads = 1;  // LibTorch intra-op threads (0 = leave LibTorch's setting)

  template <typename V>
  void Visit(V& v) {
    v("checkpoint", checkpoint, "folder with config.yaml and model.pt from `g2dp train occupancy`");
    v("threads", threads, "LibTorch intra-op threads; 0 leaves the global setting");
  }
  bool IsValid(std::string* error) const;
};

// Loads the checkpoint; throws std::runtime_error naming the file when it is missing or broken.
std::unique_ptr<OccupancyPredictor> MakeUNetPredictor(const UNetPredictorOptions& options);

}  // namespace g2dp
