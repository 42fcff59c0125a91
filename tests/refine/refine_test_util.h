// Shared fixtures for the refine tests: a planner input on an open plane, bicycle-consistent
// samples, a static obstacle on the sampled path, and a clearance energy built from core geometry.
#pragma once

#include <memory>
#include <vector>

#include "core/energy.h"
#include "core/planner.h"
#include "core/trajectory.h"
#include "refine/clearance.h"
#include "refine/refiner.h"
#include "tests/testing/test_energies.h"

namespace g2dp::testing {

// Ego at a non-trivial global pose (so frame changes are exercised) moving at `speed`.
struct RefineScene {
  VehicleParameters vehicle;
  PlannerInput input;
  Trajectory sample;  // global frame, 31 poses at 0.1 s
};

// The NLP's own discretised bicycle rolled out from the ego with constant acceleration and
// curvature: a sample that is exactly dynamically feasible.
Trajectory RolloutSample(const Pose2& start, double speed, double accel, double curvature,
                         int num_poses, double dt);

// The request refining the scene's sample (no candidates, no energies).
RefineRequest RequestOf(const RefineScene& scene);

// A scene with the ego at (100, 50, 0.3) moving at `speed`, sample = straight constant speed.
std::unique_ptr<RefineScene> MakeStraightScene(double speed);

// Adds a static object (4.5 x 2.0) `ahead` metres along the ego heading and `left` to its left.
void AddStaticObstacle(RefineScene* scene, double ahead, double left);

// The scene's obstacles predicted in the ego frame (as the refiners see them).
std::vector<PredictedObstacle> EgoFrameObstacles(const RefineScene& scene);

// E(x) = sum_k sum_obstacles max(0, D - |c_k - q|)^2, c_k the ego box centre at pose k and q the
// obstacle centre (ego frame): a smooth-enough clearance energy written from core geometry.
class TestClearanceEnergy : public WaypointEnergy {
 public:
  TestClearanceEnergy(std::vector<Vec2> centers, double distance, double center_offset)
      : centers_(std::move(centers)), distance_(distance), offset_(center_offset) {}
  std::string_view name() const override { return "test_clearance"; }

 protected:
  double ValueAtWaypoint(int k, const Pose2& pose, double* grad) const override;

 private:
  std::vector<Vec2> centers_;
  double distance_;
  double offset_;
};

// An energy with a deliberately wrong gradient (value x^2, gradient 3x), to prove that the
// derivative checker catches errors.
class WrongGradientEnergy : public WaypointEnergy {
 public:
  std::string_view name() const override { return "wrong_gradient"; }

 protected:
  double ValueAtWaypoint(int k, const Pose2& pose, double* grad) const override;
};

// Max over k >= 1 of |a_k| from the trajectory's finite differences.
double MaxAbsAccel(const Trajectory& t);

}  // namespace g2dp::testing
