# grid_dagger: G2DP-dagger, the denoiser without any histories (current states only), with the
# same dense cost-volume guidance as grid.
# Keys (GuidedPlannerOptions, experiments/assembly/guided_planner_factory.h): `model` names the denoiser
# checkpoint checkpoints/denoiser_<model> (g2dp: 2 s neighbour histories, trained by
# experiments/configs/denoiser.yaml; dagger: current states only, the paper's G2DP-dagger, by
# denoiser_dagger.yaml), `occupancy` the predictor of the cost volume (none when no term needs one),
# `guidance` is parsed into GuidanceOptions (guidance/guidance_strategy.h). `g2dp simulate
# --planner <file name>` selects a file; dotted overrides edit it, e.g.
# planner.guidance.scale=0.8 planner.guidance.window=[6,9].
# window: [first, last] 0-based SamplerStep::step values, inclusive; the paper's "steps 8-9 of 10"
# (counted from 1) are [7, 8] = t 0.0536 and 0.0181, Diffusion Planner's 0.005 < t < 0.1.
model: dagger
occupancy: unet
occupancy_options:  # per predictor; `planner.occupancy=oracle` or constant_velocity need none
  unet: {checkpoint: checkpoints/occupancy_unet}
cost_volume: {gamma: 0.6}  # the grid planner's defaults (grid.yaml)
guidance:
  strategy: weighted_sum
  # lambda: 5, not the paper's 0.5. In g2dp's normalised state space (positions / 20 m) with psi
  # in [0, 1], lambda sigma_t^2 / alpha_t grad E moves the sample by centimetres at 0.5. With the
  # shipped denoiser (epoch 4) and U-Net cost volume on the full `hard` suite (NR) no lambda of
  # 5, 10 and 20 improved on unguided, and 5 was the least harmful (docs/guidance.md, "The
  # choice of lambda"; the shipped planner against unguided on `hard`: "... the report").
  # The dagger model's lambda is unmeasured; it follows grid.yaml.
  scale: 2.5
  window: [7, 8]
  injection: x0_straight_through
  inner_steps: 1
  terms:
    - name: grid
      weight: 1.0
      options: {aggregation: topk, k: 10, lattice_spacing: 0.0, inflation: 0.0}
