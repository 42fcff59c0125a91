#include "occupancy/cost_volume_builder.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "occupancy/occupancy_margin.h"

namespace g2dp {

bool CostVolumeOptions::IsValid(std::string* error) const {
  if (!(gamma >= 0.0 && gamma <= 1.0)) {
    if (error) *error = "gamma must be in [0, 1], got " + std::to_string(gamma);
    return false;
  }
  if (refresh_calls < 1) {
    if (error) *error = "refresh_calls must be >= 1, got " + std::to_string(refresh_calls);
    return false;
  }
  if (!(std::isfinite(margin) && margin >= 0.0 && margin <= 20.0)) {
    if (error) *error = "margin must be in [0, 20] m, got " + std::to_string(margin);
    return false;
  }
  return route.IsValid(error);
}

CostVolumeBuilder::CostVolumeBuilder(OccupancyPredictor* predictor, CostVolumeOptions options)
    : predictor_(predictor),
      options_(options),
      route_progress_(predictor->grid(), options.route),
      occupancy_(std::make_shared<std::vector<float>>()),
      route_map_(std::make_shared<std::vector<float>>()) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("CostVolumeOptions: " + error);
}

namespace {

// A deferred volume's source: the predictor's deferred O of a block, fused with R there.
class DeferredFusion : public DeferredSlices {
 public:
  DeferredFusion(std::unique_ptr<DeferredOccupancy> occupancy,
                 std::shared_ptr<std::vector<float>> occupancy_out,
                 std::shared_ptr<const std::vector<float>> route_map, const GridSpec& grid,
                 double gamma)
      : occupancy_(std::move(occupancy)),
        occupancy_out_(std::move(occupancy_out)),
        route_map_(std::move(route_map)),
        grid_(grid),
        gamma_(gamma) {}

  void Compute(const CellBlock& block, float* data) override {
    occupancy_->Compute(block, occupancy_out_->data());
    const size_t cells = grid_.cells();
    const int n = block.i_end - block.i_begin;
    for (int tau = block.tau_begin; tau < block.tau_end; ++tau) {
      for (int j = block.j_begin; j < block.j_end; ++j) {
        const size_t at = static_cast<size_t>(j) * grid_.size_x + block.i_begin;
        const size_t slice_at = (tau - 1) * cells + at;
        FuseCells(occupancy_out_->data() + slice_at, route_map_->data() + at, gamma_, n,
                  data + slice_at);
      }
    }
  }

 private:
  std::unique_ptr<DeferredOccupancy> occupancy_;
  std::shared_ptr<std::vector<float>> occupancy_out_;  // O, written block by block
  std::shared_ptr<const std::vector<float>> route_map_;
  GridSpec grid_;
  double gamma_;
};

}  // namespace

const std::vector<float>& CostVolumeBuilder::last_occupancy() const {
  if (volume_ != nullptr) volume_->ComputeAll();
  return *occupancy_;
}

bool CostVolumeBuilder::CanReuse(const PlannerInput& input) const {
  if (!fresh_valid_ || served_ >= options_.refresh_calls) return false;
  if (input.map != fresh_map_ || input.route != fresh_route_) return false;
  const double elapsed = input.time - fresh_time_;
  const double horizon = (predictor_->num_slices() - 1) * predictor_->slice_dt();
  return elapsed >= 0.0 && elapsed <= horizon;
}

std::shared_ptr<const CostVolume> CostVolumeBuilder::Build(const PlannerInput& input) {
  last_reused_ = CanReuse(input);
  if (last_reused_) {
    ++served_;
    return volume_->Reframed(ToLocal(fresh_pose_, input.ego.pose), input.time - fresh_time_);
  }
  using Ms = std::chrono::duration<double, std::milli>;
  const auto start = std::chrono::steady_clock::now();
  if (!volume_ || volume_.use_count() > 1 || volume_->SharesData()) {
    volume_ = std::make_shared<CostVolume>(predictor_->grid(), predictor_->num_slices(),
                                           predictor_->slice_dt());
  } else {
    volume_->Defer(nullptr);  // the last prediction's values that were never read
  }
  // Buffers a still-deferred volume of an earlier prediction reads are left to it.
  if (occupancy_.use_count() > 1) occupancy_ = std::make_shared<std::vector<float>>();
  if (route_map_.use_count() > 1) route_map_ = std::make_shared<std::vector<float>>();
  std::unique_ptr<DeferredOccupancy> deferred;
  if (options_.deferred && options_.margin == 0.0) deferred = predictor_->PredictDeferred(input);
  if (deferred == nullptr) predictor_->Predict(input, occupancy_.get());
  const auto predicted = std::chrono::steady_clock::now();
  route_progress_.Compute(input, route_map_.get());
  const auto routed = std::chrono::steady_clock::now();
  if (deferred != nullptr) {
    occupancy_->resize(static_cast<size_t>(predictor_->num_slices()) * predictor_->grid().cells());
    volume_->Defer(std::make_shared<DeferredFusion>(std::move(deferred), occupancy_, route_map_,
                                                    predictor_->grid(), options_.gamma));
  } else {
    ApplyOccupancyMargin(predictor_->grid(), predictor_->num_slices(), options_.margin,
                         occupancy_.get());
    FuseCostVolumeInto(*occupancy_, *route_map_, options_.gamma, volume_.get());
  }
  fuse_ms_ = Ms(std::chrono::steady_clock::now() - routed).count();
  predict_ms_ = Ms(predicted - start).count();
  route_ms_ = Ms(routed - predicted).count();
  fresh_valid_ = true;
  served_ = 1;
  fresh_pose_ = input.ego.pose;
  fresh_time_ = input.time;
  fresh_map_ = input.map;
  fresh_route_ = input.route;
  ++predictions_;
  return volume_;
}

}  // namespace g2dp
