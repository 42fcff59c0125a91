#include "occupancy/unet_predictor.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "occupancy/constant_velocity_predictor.h"
#include "occupancy/occupancy_training.h"
#include "occupancy/unet_model.h"

namespace g2dp {

bool UNetPredictorOptions::IsValid(std::string* error) const {
  if (checkpoint.empty()) {
    if (error) *error = "checkpoint must name a folder";
    return false;
  }
  if (threads < 0) {
    if (error) *error = "threads must be >= 0, got " + std::to_string(threads);
    return false;
  }
  return true;
}

namespace {

class UNetPredictor : public OccupancyPredictor {
 public:
  explicit UNetPredictor(const UNetPredictorOptions& options) {
    namespace fs = std::filesystem;
    const fs::path dir(options.checkpoint);
    const fs::path config_path = dir / "config.yaml";
    const fs::path model_path = dir / "model.pt";
    if (!fs::exists(config_path) || !fs::exists(model_path)) {
      throw std::runtime_error("unet occupancy predictor: checkpoint '" + dir.string() +
                               "' needs config.yaml and model.pt (train it with `g2dp train "
                               "occupancy`)");
    }
    const auto config =
        ReadOptions<OccupancyTrainConfig>(ConfigNode::FromFile(config_path.string()));
    model_config_ = config.model;
    grid_.grid = model_config_.raster.grid;
    grid_.num_slices = model_config_.num_slices;
    grid_.slice_dt = model_config_.slice_dt;
    rasterizer_ = std::make_unique<BevRasterizer>(model_config_.raster);
    planes_ = UNetInputChannels(model_config_.raster, model_config_.unet, model_config_.num_slices);
    net_ = UNet(planes_, model_config_.num_slices, model_config_.unet);
    if (model_config_.unet.cv_prior) {
      cv_ = std::make_unique<ConstantVelocityPredictor>(CvPriorOptions(model_config_));
    }
    try {
      torch::load(net_, model_path.string());
    } catch (const c10::Error& e) {
      throw std::runtime_error("unet occupancy predictor: cannot load '" + model_path.string() +
                               "': " + e.what_without_backtrace());
    }
    net_->eval();
    if (options.threads > 0) torch::set_num_threads(options.threads);
    input_.resize(static_cast<size_t>(planes_) * grid_.grid.cells());
  }

  std::string_view name() const override { return "unet"; }
  const OccupancyGridOptions& grid_options() const override { return grid_; }

  void Predict(const PlannerInput& input, std::vector<float>* occupancy) override {
    rasterizer_->RasterizeInto(input, input_.data());
    const GridSpec& g = grid_.grid;
    if (cv_) {
      cv_->PredictInto(
          input,
          input_.data() + static_cast<size_t>(UNetInputChannels(model_config_.raster)) * g.cells());
    }
    const torch::Tensor x = torch::from_blob(input_.data(), {1, planes_, g.size_y, g.size_x});
    occupancy->resize(static_cast<size_t>(grid_.num_slices) * g.cells());
    net_->Probabilities(x, occupancy->data());
  }

 private:
  OccupancyModelConfig model_config_;
  OccupancyGridOptions grid_;
  std::unique_ptr<BevRasterizer> rasterizer_;
  UNet net_{nullptr};
  int64_t planes_ = 0;
  std::unique_ptr<ConstantVelocityPredictor> cv_;  // the cv_prior planes; null without cv_prior
  std::vector<float> input_;
};

}  // namespace

std::unique_ptr<OccupancyPredictor> MakeUNetPredictor(const UNetPredictorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("unet occupancy predictor: " + error);
  return std::make_unique<UNetPredictor>(options);
}

}  // namespace g2dp
