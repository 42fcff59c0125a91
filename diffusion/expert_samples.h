// Training samples from expert logs: the PlannerInput the planner would see at a frame of a
// scenario (ego from the expert log, agents with their observed history) and the expert's future
// as the target, optionally with Diffusion Planner's state-perturbation augmentation.
//
// Augmentation (reference_planners.md 2.7): with probability p, and only when the ego moves at
// >= min_speed, the current pose is shifted laterally by u_y ~ U[-max_lateral, max_lateral] and
// rotated by u_th ~ U[-max_yaw, max_yaw]; the target future re-joins the expert path over
// `blend_poses` poses with the quintic smoothstep w(s) = 1 - (10 s^3 - 15 s^4 + 6 s^5), so pose k
// of the target is expert_k + w(k / blend_poses) * offset (in position and heading).
//
// State dropout (PlanTF's remedy for a planner that copies the ego's speed instead of reading the
// scene): with probability `dynamics_dropout`, drawn per sample on its own stream, the ego's speed
// and acceleration inputs (ego_current channels 4-5, models with ego_dynamics) are zeroed, so the
// model must also plan from the scene alone. Inference always sees them.
#pragma once

#include <string>
#include <vector>

#include "core/planner.h"
#include "core/rng.h"
#include "core/trajectory.h"

namespace g2dp {

struct AugmentationOptions {
  double probability = 0.5;
  double min_speed = 2.0;         // m/s
  double max_lateral = 0.75;      // m
  double max_yaw = 0.35;          // rad
  double max_speed_change = 1.0;  // m/s added to the ego speed input
  int blend_poses = 20;
  double dynamics_dropout = 0.0;  // share of samples whose speed / acceleration inputs are zeroed

  template <typename V>
  void Visit(V& v) {
    v("probability", probability, "share of perturbed samples");
    v("min_speed", min_speed, "m/s, only samples at least this fast are perturbed");
    v("max_lateral", max_lateral, "m, lateral shift bound");
    v("max_yaw", max_yaw, "rad, heading perturbation bound");
    v("max_speed_change", max_speed_change, "m/s, speed input perturbation bound");
    v("blend_poses", blend_poses, "poses over which the target re-joins the expert");
    v("dynamics_dropout", dynamics_dropout,
      "share of samples whose ego speed / acceleration inputs are zeroed (ego_dynamics models)");
  }
  bool IsValid(std::string* error) const;
};

// Frames of a scenario usable as samples: the start frame to the last frame with `future_poses`
// expert poses after it.
std::vector<int> SampleFrames(const Scenario& scenario, int future_poses);

// The PlannerInput at `frame` from the expert log: ego = expert_log[frame], `history` samples of
// ego and agent history (invalid where unobserved), agents valid at the frame. The input points
// into `scenario` (map, route, vehicle) and must not outlive it.
void ExpertInputAt(const Scenario& scenario, int frame, int history, PlannerInput* input);

// The expert's poses from `frame` to frame + future_poses (pose 0 = current), global frame.
Trajectory ExpertFuture(const Scenario& scenario, int frame, int future_poses);

// Applies the augmentation in place to the input's ego state and the target (both global).
// Returns true when the sample was perturbed.
bool PerturbSample(const AugmentationOptions& options, Rng& rng, PlannerInput* input,
                   Trajectory* target);

// Whether the sample's ego dynamics inputs are dropped: a draw u ~ U[0, 1) from `rng` (made only
// when dynamics_dropout > 0) below dynamics_dropout.
bool DropsDynamics(const AugmentationOptions& options, Rng& rng);

}  // namespace g2dp
