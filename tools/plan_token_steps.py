#!/usr/bin/env python3
"""The DiT's token boundaries in the logged plans, and the same plans smoothed in time.

Usage: tools/plan_token_steps.py OUT.png SAMPLED_LOGS:LABEL [SMOOTHED_LOGS:LABEL ...]

Left: the speed of each pose (|p_k - p_{k-1}| / dt) of three logged plans of the first folder
(the calls with the largest jumps at the 5-pose token boundaries), and the same plans smoothed
by diffusion/plan_smoothing.h's Whittaker smoother at lambda 10, recomputed here with numpy.
Right: per folder, the distribution over the planning calls of each plan's largest implied
acceleration max_j |p_{j+1} - 2 p_j + p_{j-1}| / dt^2, j >= 2 (evaluation/plan_consistency.h).
Prints per folder: the calls, the mean |p_{k+1} - 2 p_k + p_{k-1}| at the token boundaries
(k = 5, 10, ..., 25, and the pose after each) and inside the tokens, their ratio, and the median
largest implied acceleration. Folders are `g2dp simulate --save-logs` outputs (their
logs/*.json.gz). Used in
docs/recorded_data.md, "The DiT's token boundaries".
"""
import glob
import gzip
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def plans(folder):
    paths = sorted(glob.glob(folder + "/logs/*.json.gz"))
    if not paths:
        sys.exit(folder + ": no logs/*.json.gz (run g2dp simulate with --save-logs)")
    for path in paths:
        with gzip.open(path, "rt") as f:
            for step in json.load(f)["steps"]:
                poses = (step.get("plan") or {}).get("poses") or []
                if len(poses) >= 31:
                    yield np.array([p[:2] for p in poses]), step["plan"]["dt"]


def smooth(p, lam):
    """q = argmin sum |q_k - p_k|^2 + lam sum |second difference|^2, q_0 = p_0."""
    t = len(p) - 1
    d = np.zeros((t - 1, t + 1))
    for j in range(1, t):
        d[j - 1, j - 1:j + 2] = [1.0, -2.0, 1.0]
    free = d[:, 1:]
    a = np.eye(t) + lam * free.T @ free
    q = p.copy()
    q[1:] = np.linalg.solve(a, p[1:] - lam * np.outer(free.T @ d[:, 0], p[0]))
    return q


def peak_accel(p, dt):
    dd = p[3:] - 2.0 * p[2:-1] + p[1:-2]
    return np.linalg.norm(dd, axis=1).max() / dt**2


def boundary_ratio(all_plans):
    """Mean second difference at the token boundaries and inside the tokens."""
    at, inside = [], []
    for p, _ in all_plans:
        dd = np.linalg.norm(p[2:] - 2.0 * p[1:-1] + p[:-2], axis=1)  # dd[k - 1]: at pose k
        at += [dd[k - 1] for k in (5, 6, 10, 11, 15, 16, 20, 21, 25, 26)]
        inside += [dd[k - 1] for k in range(2, 30) if k % 5 not in (0, 1)]
    return np.mean(at), np.mean(inside)


def speeds(p, dt):
    return np.linalg.norm(np.diff(p, axis=0), axis=1) / dt


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, folders = sys.argv[1], [a.rsplit(":", 1) for a in sys.argv[2:]]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    first = list(plans(folders[0][0]))
    boundary = [5, 10, 15, 20, 25]
    jump = [np.abs(np.diff(speeds(p, dt))[boundary]).mean() for p, dt in first]
    for rank, i in enumerate(np.argsort(jump)[::-1][:3]):
        p, dt = first[i]
        colour = "C%d" % rank
        left.plot(range(1, 31), speeds(p, dt), "-o", ms=3, color=colour, alpha=0.5,
                  label="sampled" if rank == 0 else None)
        left.plot(range(1, 31), speeds(smooth(p, 10.0), dt), "-", lw=2, color=colour,
                  label="smoothed, lambda 10" if rank == 0 else None)
    for b in boundary:
        left.axvline(b + 0.5, color="0.85", lw=0.8, zorder=0)
    left.set_xlabel("pose k (0.1 s apart; grey: token boundaries)")
    left.set_ylabel("|p_k - p_{k-1}| / dt (m/s)")
    left.set_title("three plans of " + folders[0][1])
    left.legend()
    bins = np.logspace(-1, 3, 41)
    for folder, label in folders:
        all_plans = list(plans(folder))
        peaks = [peak_accel(p, dt) for p, dt in all_plans]
        at, inside = boundary_ratio(all_plans)
        print("%s: %d calls, second difference at token boundaries %.3f m, inside %.3f m (%.1fx), "
              "median largest implied acceleration %.1f m/s^2" %
              (label, len(all_plans), at, inside, at / inside, np.median(peaks)))
        right.hist(peaks, bins=bins, histtype="step", lw=1.5,
                   label="%s (median %.1f)" % (label, np.median(peaks)))
    right.set_xscale("log")
    right.set_xlabel("largest implied acceleration of a plan (m/s^2)")
    right.set_ylabel("planning calls")
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
