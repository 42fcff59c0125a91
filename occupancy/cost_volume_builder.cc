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
    : predictor_(predictor), options_(options), route_progress_(predictor->grid(), options.route) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("CostVolumeOptions: " + error);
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
  predictor_->Predict(input, &occupancy_);
  const auto predicted = std::chrono::steady_clock::now();
  route_progress_.Compute(input, &route_map_);
  const auto routed = std::chrono::steady_clock::now();
  if (!volume_ || volume_.use_count() > 1 || volume_->SharesData()) {
    volume_ = std::make_shared<CostVolume>(predictor_->grid(), predictor_->num_slices(),
                                           predictor_->slice_dt());
  }
  ApplyOccupancyMargin(predictor_->grid(), predictor_->num_slices(), options_.margin, &occupancy_);
  FuseCostVolumeInto(occupancy_, route_map_, options_.gamma, volume_.get());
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
