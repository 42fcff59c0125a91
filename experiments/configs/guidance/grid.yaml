# grid: G2DP, dense cost-volume guidance (paper section III.C): top-K (K = 10) footprint cost per
# step on psi_tau, summed over tau, lambda = 2.5 (see below) in steps 8-9 of 10.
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
occupancy: unet
occupancy_options:  # per predictor; `planner.occupancy=oracle` or constant_velocity need none
  unet: {checkpoint: checkpoints/occupancy_unet}
# gamma 0.6, lambda 2.5 and the top-10 footprint were chosen on `tune`, NR and R, by rules fixed
# before the runs (experiments/ablations/occupancy_gamma.yaml, guidance_scale.yaml,
# grid_defaults.yaml, footprint_aggregation.yaml; docs/guidance.md, "Tuning on tune"); until
# then they were 0.95, 5 and top-15.
cost_volume: {gamma: 0.6}
guidance:
  strategy: weighted_sum
  # lambda: 2.5, not the paper's 0.5. In g2dp's normalised state space (positions / 20 m) with
  # psi in [0, 1], lambda sigma_t^2 / alpha_t grad E moves the sample by centimetres at 0.5.
  scale: 2.5
  window: [7, 8]
  injection: x0_straight_through
  inner_steps: 1
  terms:
    - name: grid
      weight: 1.0
      options: {aggregation: topk, k: 10, lattice_spacing: 0.0, inflation: 0.0}
