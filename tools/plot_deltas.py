#!/usr/bin/python3
"""Draws an experiment's per-variant score deltas to its baseline (--baseline, else the first
variant of the rows) with paired 95 % bootstrap intervals over scenarios (2000 resamples,
seeded), one panel per suite and mode. Several rows files are read as one (a row already read
from an earlier file, same variant, suite, mode, scenario and seed, is skipped); --variants
"A|B|C" keeps those variants in that order, --suites s1,s2 those suites.

Usage: tools/plot_deltas.py ROWS.csv.gz [ROWS.csv.gz ...] OUT.png [--baseline LABEL]
           [--variants "A|B"] [--suites s1,s2]
Runs on Debian's python3 with python3-matplotlib and python3-pandas (tools/install_deps.sh)."""
import argparse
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


def read_rows(files, variants, suites):
    keys = ["variant", "suite", "mode", "scenario_id", "seed"]
    df = pd.concat([pd.read_csv(f) for f in files]).drop_duplicates(subset=keys, keep="first")
    if suites:
        df = df[df["suite"].isin(suites)]
    if variants:
        missing = [v for v in variants if v not in set(df["variant"])]
        if missing:
            sys.exit(f"plot_deltas: no rows of variant(s) {missing} in {files}")
        df = df[df["variant"].isin(variants)]
    df.loc[df["status"] != "ok", "score"] = 0.0  # failed runs count as 0
    return df


def main():
    parser = argparse.ArgumentParser(usage=__doc__)
    parser.add_argument("paths", nargs="+")
    parser.add_argument("--baseline")
    parser.add_argument("--variants")
    parser.add_argument("--suites")
    a = parser.parse_args()
    if len(a.paths) < 2:
        sys.exit(__doc__)
    out = a.paths[-1]
    chosen = a.variants.split("|") if a.variants else None
    df = read_rows(a.paths[:-1], chosen, a.suites.split(",") if a.suites else None)
    variants = chosen or list(dict.fromkeys(df["variant"]))
    baseline = a.baseline or variants[0]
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
        first = ax is axes[0][0]
        ax.set_yticks(y, labels if first else [""] * len(labels))  # the same variants in each
        ax.invert_yaxis()
        ax.set_xlabel(f"score delta to {baseline} (x100)")
        ax.set_title(f"{suite} {mode.upper()}, n = {len(base)}")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
