#!/usr/bin/python3
"""Draws an experiment's per-variant score deltas to its baseline (--baseline, else the first
variant of the rows file, which is sorted by label) with paired
95 % bootstrap intervals over scenarios (2000 resamples, seeded), one panel per suite and mode.

Usage: tools/plot_deltas.py ROWS.csv.gz OUT.png [--baseline LABEL]
Runs on Debian's python3 with python3-matplotlib and python3-pandas (tools/install_deps.sh)."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd


def paired_interval(diffs, resamples=2000, seed=20261218):
    rng = np.random.default_rng(seed)
    means = diffs[rng.integers(0, len(diffs), (resamples, len(diffs)))].mean(axis=1)
    return diffs.mean(), np.quantile(means, 0.025), np.quantile(means, 0.975)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) < 2:
        sys.exit(__doc__)
    df = pd.read_csv(args[0])
    df.loc[df["status"] != "ok", "score"] = 0.0  # failed runs count as 0
    variants = list(dict.fromkeys(df["variant"]))
    baseline = sys.argv[sys.argv.index("--baseline") + 1] if "--baseline" in sys.argv else variants[0]
    panels = list(dict.fromkeys(zip(df["suite"], df["mode"])))
    fig, axes = plt.subplots(1, len(panels), figsize=(4 + 3 * len(panels), 3.6), squeeze=False)
    for ax, (suite, mode) in zip(axes[0], panels):
        sel = df[(df["suite"] == suite) & (df["mode"] == mode)]
        base = sel[sel["variant"] == baseline].set_index(["scenario_id", "seed"])["score"]
        labels, est, lo, hi = [], [], [], []
        for v in variants:
            if v == baseline:
                continue
            other = sel[sel["variant"] == v].set_index(["scenario_id", "seed"])["score"]
            shared = base.index.intersection(other.index)
            if len(shared) == 0:
                continue
            e, l, h = paired_interval(100.0 * (other[shared] - base[shared]).to_numpy())
            labels.append(v)
            est.append(e)
            lo.append(e - l)
            hi.append(h - e)
        y = np.arange(len(labels))
        colors = ["C2" if l > 0 else ("C3" if e + h < 0 else "C0")
                  for e, l, h in zip(est, np.array(est) - np.array(lo), hi)]
        ax.barh(y, est, xerr=[lo, hi], capsize=3, color=colors)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_yticks(y, labels)
        ax.invert_yaxis()
        ax.set_xlabel(f"score delta to {baseline} (x100)")
        ax.set_title(f"{suite} {mode.upper()}, n = {len(base)}")
    fig.tight_layout()
    fig.savefig(args[1], dpi=110)
    print("wrote", args[1])


if __name__ == "__main__":
    main()
