#!/usr/bin/env python3
"""The ego's speed change over a scene, over the logs of `g2dp simulate --save-logs`.

Usage: tools/route_end_speed.py [--out FIGURE.png] LABEL=LOG_FOLDER ...

For every log: the ego's speed at each step minus its speed at the start, v(t) - v(0). Per folder
prints the number of logs and the median of v(t) - v(0) at 2 s and at each log's last step; with
--out draws, for every folder, the distribution over its logs of the change at the last step (an
empirical CDF: the scenes differ in length, so a curve over time would mix scenes).
Used in docs/recorded_data.md, "The route's end".
"""
import glob
import gzip
import json
import statistics
import sys


def speed_changes(folder):
    paths = sorted(glob.glob(folder + "/*.json.gz"))
    if not paths:
        sys.exit(folder + ": no *.json.gz logs (run g2dp simulate with --save-logs)")
    runs = []
    for path in paths:
        with gzip.open(path, "rt") as f:
            steps = json.load(f)["steps"]
        speeds = [step["ego"][4] for step in steps]  # [t, x, y, heading, vx, ...]
        runs.append([v - speeds[0] for v in speeds])
    return runs


def main():
    args = sys.argv[1:]
    out = None
    if "--out" in args:
        k = args.index("--out")
        if k + 1 >= len(args):
            sys.exit("--out needs a file name")
        out = args[k + 1]
        args = args[:k] + args[k + 2:]
    if not args or any("=" not in a for a in args):
        sys.exit(__doc__)
    curves = []
    for arg in args:
        label, folder = arg.split("=", 1)
        runs = speed_changes(folder)
        at_2s = [r[20] for r in runs if len(r) > 20]
        last = [r[-1] for r in runs]
        print(f"{label}: {len(runs)} logs, median v(t) - v(0) at 2 s "
              f"{statistics.median(at_2s) if at_2s else float('nan'):+.2f} m/s "
              f"({len(at_2s)} logs that long), at the last step {statistics.median(last):+.2f} m/s")
        curves.append((label, sorted(last)))
    if out:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        for label, last in curves:
            ax.step(last, [(k + 1) / len(last) for k in range(len(last))], where="post",
                    label=f"{label} (median {statistics.median(last):+.1f} m/s)")
        ax.axvline(0.0, color="grey", lw=0.8)
        ax.set_xlabel("ego speed at the scene's last step minus its start speed (m/s)")
        ax.set_ylabel("share of scenes")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
