#include "occupancy/cost_volume_builder.h"

#include <stdexcept>

namespace g2dp {

bool CostVolumeOptions::IsValid(std::string* error) const {
  if (!(gamma >= 0.0 && gamma <= 1.0)) {
    if (error) *error = "gamma must be in [0, 1], got " + std::to_string(gamma);
    return false;
  }
  return route.IsValid(error);
}

CostVolumeBuilder::CostVolumeBuilder(OccupancyPredictor* predictor, CostVolumeOptions options)
    : predictor_(predictor), options_(options), route_progress_(predictor->grid(), options.route) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("CostVolumeOptions: " + error);
}

std::shared_ptr<const CostVolume> CostVolumeBuilder::Build(const PlannerInput& input) {
  predictor_->Predict(input, &occupancy_);
  route_progress_.Compute(input, &route_map_);
  if (!volume_ || volume_.use_count() > 1) {
    volume_ = std::make_shared<CostVolume>(predictor_->grid(), predictor_->num_slices(),
                                           predictor_->slice_dt());
  }
  FuseCostVolumeInto(occupancy_, route_map_, options_.gamma, volume_.get());
  return volume_;
}

}  // namespace g2dp
