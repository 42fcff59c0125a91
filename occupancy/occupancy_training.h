// Training data and the training loop of the occupancy U-Net (`g2dp train occupancy`), torch-free
// in this header.
//
// A sample is a (scenario, frame) of a logged scenario: input = the BevRasters of
// LogPlannerInput(scenario, frame) (P then M planes), label = the oracle footprints of slices
// tau = 1..T_occ; with unet.cv_prior the constant_velocity slices follow the rasters in the
// input. Samples are built on the fly (a few ms each) instead of being stored.
//
// Loss: focal loss (Lin et al. 2017) on the logits z with p = sigmoid(z),
//   FL = -alpha y (1 - p)^g log p - (1 - alpha) (1 - y) p^g log(1 - p),
// summed over all cells and slices and divided by max(1, number of positive cells) in the batch.
//
// Checkpoints: the output folder holds config.yaml (this config, resolved), model.pt, optimizer.pt,
// state.json (epochs done, step, best validation loss), loss_curve.csv (one row per logged step
// and per validation) and metrics.json (the last validation). A run resumes from state.json when
// it exists, continuing with the next epoch.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "occupancy/bev_rasterizer.h"
#include "occupancy/constant_velocity_predictor.h"
#include "occupancy/occupancy_metrics.h"
#include "occupancy/unet_options.h"

namespace g2dp {

// What a checkpoint needs to be used: the rasters, the time axis and the network.
struct OccupancyModelConfig {
  BevRasterOptions raster;
  int num_slices = 30;
  double slice_dt = 0.1;
  UNetOptions unet;

  template <typename V>
  void Visit(V& v) {
    v("raster", raster, "BEV input rasters (grid, history)");
    v("num_slices", num_slices, "T_occ: predicted future slices");
    v("slice_dt", slice_dt, "seconds between predicted slices");
    v("unet", unet, "network size");
  }
  bool IsValid(std::string* error) const;
};

struct OccupancyTrainOptions {
  std::string train_suite = "data/suites/train";
  std::string val_suite = "data/suites/val";
  std::string output = "checkpoints/occupancy_unet";
  int epochs = 8;
  int steps_per_epoch = 0;  // 0: one pass over the training samples
  int batch_size = 4;
  double learning_rate = 2e-3;
  double weight_decay = 0.0;
  double focal_alpha = 0.5;
  double focal_gamma = 2.0;
  int frame_stride = 10;  // scenario frames between samples
  int max_scenarios = 0;  // 0: all of the suite
  int max_val_samples = 64;
  int log_every = 10;  // steps between progress lines / loss-curve rows
  int threads = 2;     // LibTorch intra-op threads
  std::uint64_t seed = 0;

  template <typename V>
  void Visit(V& v) {
    v("train_suite", train_suite, "suite folder or index of training scenarios");
    v("val_suite", val_suite, "suite folder or index of validation scenarios");
    v("output", output, "checkpoint folder (resumed from when it holds state.json)");
    v("epochs", epochs, "epochs to train");
    v("steps_per_epoch", steps_per_epoch, "optimiser steps per epoch; 0 = one pass");
    v("batch_size", batch_size, "samples per step");
    v("learning_rate", learning_rate, "Adam learning rate");
    v("weight_decay", weight_decay, "Adam weight decay");
    v("focal_alpha", focal_alpha, "focal-loss weight of occupied cells");
    v("focal_gamma", focal_gamma, "focal-loss focusing exponent");
    v("frame_stride", frame_stride, "scenario frames between samples");
    v("max_scenarios", max_scenarios, "use at most this many scenarios per suite; 0 = all");
    v("max_val_samples", max_val_samples, "validation samples per epoch");
    v("log_every", log_every, "steps between progress lines and loss-curve rows");
    v("threads", threads, "LibTorch intra-op threads");
    v("seed", seed, "seed of the sample order");
  }
  bool IsValid(std::string* error) const;
};

struct OccupancyTrainConfig {
  OccupancyModelConfig model;
  OccupancyTrainOptions train;

  template <typename V>
  void Visit(V& v) {
    v("model", model, "what the checkpoint contains");
    v("train", train, "how it is trained");
  }
  bool IsValid(std::string* error) const;
};

struct OccupancySampleRef {
  int scenario = 0;
  int frame = 0;
};

// Frames with a full label horizon (frame + T_occ slices inside the log), every `frame_stride`
// frames from each scenario's start frame.
std::vector<OccupancySampleRef> EnumerateOccupancySamples(const std::vector<Scenario>& scenarios,
                                                          const OccupancyModelConfig& model,
                                                          int frame_stride);

// The constant_velocity predictor that supplies the cv_prior input planes (UNetOptions::cv_prior):
// default ConstantVelocityOptions on the model's grid and time axis, i.e. the predictor that
// `g2dp eval occupancy` compares against. Training and the `unet` predictor both use it.
ConstantVelocityOptions CvPriorOptions(const OccupancyModelConfig& model);

// Builds input and label planes of one sample into caller buffers (input_planes() * cells and
// num_slices * cells floats). Input: the rasters, then (with cv_prior) the num_slices
// constant_velocity slices of the same PlannerInput.
class OccupancySampleBuilder {
 public:
  explicit OccupancySampleBuilder(const OccupancyModelConfig& model);
  int input_planes() const;
  int cells() const { return model_.raster.grid.cells(); }
  void Build(const Scenario& scenario, int frame, float* input, float* label);

 private:
  OccupancyModelConfig model_;
  BevRasterizer rasterizer_;
  BevRasters rasters_;
  std::unique_ptr<ConstantVelocityPredictor> cv_;  // null without cv_prior
};

// Reads the scenarios of a suite (at most max_scenarios, 0 = all); throws naming the file.
std::vector<Scenario> LoadSuite(const std::string& suite, int max_scenarios);

struct OccupancyTrainResult {
  int epochs_done = 0;
  std::int64_t steps = 0;
  double first_train_loss = 0.0;  // mean loss of the first logged window of this run
  double last_train_loss = 0.0;   // mean loss of the last logged window
  double last_val_loss = 0.0;
  std::vector<HorizonMetrics> last_val_metrics;  // at 1 s, 2 s, 3 s (those within T_occ)
  bool resumed = false;
};

// Trains (or resumes) into config.train.output. `progress` receives one line per log_every
// steps with loss, rate and ETA, and one per validation.
OccupancyTrainResult TrainOccupancyUNet(const OccupancyTrainConfig& config,
                                        const std::vector<Scenario>& train,
                                        const std::vector<Scenario>& val, std::ostream& progress);

// The standard evaluation horizons (1 s, 2 s, 3 s) as slice indices within num_slices.
std::vector<int> EvaluationHorizons(int num_slices, double slice_dt);

}  // namespace g2dp
