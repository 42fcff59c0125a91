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

// The U-Net's prediction of one frame with its full-resolution stage left to the regions read: the
// frame's input planes and head logits, and the fused stage they were made with.
class DeferredUNetOccupancy : public DeferredOccupancy {
 public:
  DeferredUNetOccupancy(std::shared_ptr<const std::vector<float>> input, torch::Tensor head,
                        std::shared_ptr<const UNetTail> tail, const GridSpec& grid,
                        std::shared_ptr<UNetTail::Scratch> scratch)
      : input_(std::move(input)),
        head_(std::move(head)),
        tail_(std::move(tail)),
        scratch_(std::move(scratch)) {
    frame_ = {head_.data_ptr<float>(),
              static_cast<int>(head_.size(2)),
              static_cast<int>(head_.size(3)),
              input_->data(),
              grid.size_y,
              grid.size_x};
    tail_->InitScratch(frame_, scratch_.get());
  }

  void Compute(const CellBlock& block, float* occupancy) override {
    tail_->RunRegion(frame_,
                     {block.tau_begin - 1, block.tau_end - 1, block.j_begin, block.j_end,
                      block.i_begin, block.i_end},
                     scratch_.get(), occupancy);
  }

 private:
  std::shared_ptr<const std::vector<float>> input_;
  torch::Tensor head_;
  std::shared_ptr<const UNetTail> tail_;
  UNetTail::Frame frame_;
  std::shared_ptr<UNetTail::Scratch> scratch_;
};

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
  }

  std::string_view name() const override { return "unet"; }
  const OccupancyGridOptions& grid_options() const override { return grid_; }

  void Predict(const PlannerInput& input, std::vector<float>* occupancy) override {
    const torch::Tensor x = InputPlanes(input);
    occupancy->resize(static_cast<size_t>(grid_.num_slices) * grid_.grid.cells());
    net_->Probabilities(x, occupancy->data());
  }

  std::unique_ptr<DeferredOccupancy> PredictDeferred(const PlannerInput& input) override {
    if (!UNetTail::Supported(static_cast<int>(planes_))) return nullptr;
    const torch::Tensor x = InputPlanes(input);
    torch::Tensor head;
    std::shared_ptr<const UNetTail> tail = net_->HeadForRegions(x, &head);
    if (tail == nullptr) return nullptr;
    if (scratch_ == nullptr || scratch_.use_count() > 1) {
      scratch_ = std::make_shared<UNetTail::Scratch>();
    }
    return std::make_unique<DeferredUNetOccupancy>(input_, std::move(head), std::move(tail),
                                                   grid_.grid, scratch_);
  }

 private:
  OccupancyModelConfig model_config_;
  OccupancyGridOptions grid_;
  std::unique_ptr<BevRasterizer> rasterizer_;
  UNet net_{nullptr};
  int64_t planes_ = 0;
  // The network's input planes of `input` (rasters, then the p_cv planes), in input_: a fresh
  // buffer when a deferred prediction still holds the last one.
  torch::Tensor InputPlanes(const PlannerInput& input) {
    const GridSpec& g = grid_.grid;
    if (input_ == nullptr || input_.use_count() > 1) {
      input_ = std::make_shared<std::vector<float>>(static_cast<size_t>(planes_) * g.cells());
    }
    rasterizer_->RasterizeInto(input, input_->data());
    if (cv_) {
      cv_->PredictInto(
          input, input_->data() +
                     static_cast<size_t>(UNetInputChannels(model_config_.raster)) * g.cells());
    }
    return torch::from_blob(input_->data(), {1, planes_, g.size_y, g.size_x});
  }

  std::unique_ptr<ConstantVelocityPredictor> cv_;  // the cv_prior planes; null without cv_prior
  std::shared_ptr<std::vector<float>> input_;
  std::shared_ptr<UNetTail::Scratch> scratch_;  // the deferred predictions', reused when free
};

}  // namespace

std::unique_ptr<OccupancyPredictor> MakeUNetPredictor(const UNetPredictorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("unet occupancy predictor: " + error);
  return std::make_unique<UNetPredictor>(options);
}

}  // namespace g2dp
