# The denoiser's size (issue 20, "Size study"): the shipped G2DP denoiser (hidden 128, 4 heads,
# 1 + 2 layers, 30 future poses; experiments/configs/denoiser.yaml) against the same recipe at
# Diffusion Planner's sizes (hidden 192, 6 heads, 3 + 3 layers, 80 future poses;
# denoiser_dp_size.yaml), both trained by `g2dp train denoiser` on the same `train` suite with the
# same schedule (8 epochs, AdamW 5e-4, cosine, EMA 0.999, seed 3407). An 8 s plan needs 8 s of
# expert future, so the larger model sees the 144 360 frames of `train` that have it (the shipped
# one 244 610): size and horizon are one option, as Diffusion Planner ships them.
# The G2DP rows are domain_randomization.yaml's (tune) and guidance_report.yaml's (hard, None):
# same planner file, scenarios and seed, copied under this label.
# Unguided, so that the comparison is the network's alone. The choice is made on `tune` and
# fixed here before the run: the larger model ships if its paired score delta on `tune` excludes
# 0 upward in NR or R and downward in neither; `hard` and `val` report. The shipped model's `val`
# rows were run in the same sitting as the larger model's.
name: denoiser_size
description: the shipped denoiser against Diffusion Planner's sizes, unguided, tune, hard and val NR and R
suites: [tune, hard, val]
modes: [nr, r]
diagnostics: closed_loop
baseline: G2DP (1.27 M)
latency: true
variants:
  - {label: G2DP (1.27 M), planner: unguided}
  - {label: "G2DP at Diffusion Planner's sizes (4.61 M)", planner: unguided, overrides: {model: dp_size}}
