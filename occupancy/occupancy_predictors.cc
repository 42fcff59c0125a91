#include "occupancy/constant_velocity_predictor.h"
#include "occupancy/occupancy_predictor.h"
#include "occupancy/oracle_predictor.h"
#include "occupancy/unet_predictor.h"

namespace g2dp {

void RegisterBuiltinOccupancyPredictors(OccupancyPredictorRegistry& registry) {
  registry.Register(
      "oracle", "true future footprints from the log, rasterised (privileged)",
      [](const ConfigNode& node) -> std::unique_ptr<OccupancyPredictor> {
        return std::make_unique<OraclePredictor>(ReadOptions<OraclePredictorOptions>(node));
      });
  registry.Register("constant_velocity",
                    "current boxes propagated at constant speed and yaw rate, Gaussian spread",
                    [](const ConfigNode& node) -> std::unique_ptr<OccupancyPredictor> {
                      return std::make_unique<ConstantVelocityPredictor>(
                          ReadOptions<ConstantVelocityOptions>(node));
                    });
  registry.Register("unet", "learned U-Net on BEV rasters (checkpoint from `g2dp train occupancy`)",
                    [](const ConfigNode& node) -> std::unique_ptr<OccupancyPredictor> {
                      return MakeUNetPredictor(ReadOptions<UNetPredictorOptions>(node));
                    });
}

}  // namespace g2dp
