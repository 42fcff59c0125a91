# sparse_predicted: Diffusion Planner's instance-level collision guidance against constant-velocity
# neighbour predictions, reference_planners.md 2.6.
# Keys (GuidedPlannerOptions, experiments/assembly/guided_planner_factory.h): `model` names the denoiser
# checkpoint checkpoints/denoiser_<model> (g2dp: 2 s neighbour histories, trained by
# experiments/configs/denoiser.yaml; dagger: current states only, the paper's G2DP-dagger, by
# denoiser_dagger.yaml), `occupancy` the predictor of the cost volume (none when no term needs one),
# `guidance` is parsed into GuidanceOptions (guidance/guidance_strategy.h). `g2dp simulate
# --planner <file name>` selects a file; dotted overrides edit it, e.g.
# planner.guidance.scale=0.8 planner.guidance.window=[6,9].
# window: [first, last] 0-based SamplerStep::step values, inclusive; the paper's "steps 8-9 of 10"
# (counted from 1) are [7, 8] = t 0.0536 and 0.0181, Diffusion Planner's 0.005 < t < 0.1.
model: g2dp
occupancy: none
guidance:
  strategy: weighted_sum
  scale: 0.5
  window: [7, 8]
  injection: x0_straight_through
  inner_steps: 1
  terms:
    - name: sparse
      weight: 1.0
      options: {neighbours: predicted, distance: diffusion_planner, inflation: 1.0, clip_distance: 1.0,
                center_offset: 1.67, energy_scale: 3.0, lateral_only: true, smooth: true}
