#!/usr/bin/env python3
"""The plan's speed against the ego's, over the logs of `g2dp simulate --save-logs`.

Usage: tools/plan_speed_gap.py LOG_FOLDER

For every planning call: the plan's mean speed over 0.1-0.5 s (the path length from pose 1 to
pose 5 over 0.4 s) minus the ego's speed at the call. Over every driven step: the share of the
ego's accelerations outside nuPlan's comfort bounds [-4.05, 2.40] m/s^2 and the p90 of their
absolute value. Percentiles interpolate linearly between order statistics. Prints one line.
Used in docs/recorded_data.md, "The plan's speed against the ego's".
"""
import glob
import gzip
import json
import math
import sys


def percentile(values, q):
    values = sorted(values)
    k = (len(values) - 1) * q / 100.0
    lo = math.floor(k)
    hi = min(lo + 1, len(values) - 1)
    return values[lo] + (values[hi] - values[lo]) * (k - lo)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    paths = sorted(glob.glob(sys.argv[1] + "/*.json.gz"))
    if not paths:
        sys.exit(sys.argv[1] + ": no *.json.gz logs (run g2dp simulate with --save-logs)")
    gaps, accelerations = [], []
    for path in paths:
        with gzip.open(path, "rt") as f:
            log = json.load(f)
        for step in log["steps"]:
            ego = step["ego"]  # [t, x, y, heading, vx, vy, ax, ...]
            accelerations.append(ego[6])
            plan = step.get("plan") or {}
            poses = plan.get("poses") or []
            if len(poses) < 6:
                continue
            length = sum(math.hypot(poses[k + 1][0] - poses[k][0], poses[k + 1][1] - poses[k][1])
                         for k in range(1, 5))
            gaps.append(length / (4 * plan["dt"]) - ego[4])
    absolute = [abs(g) for g in gaps]
    outside = sum(1 for a in accelerations if a < -4.05 or a > 2.40) / len(accelerations)
    print("calls %d, plan minus ego speed p10 / p50 / p90 %+.2f / %+.2f / %+.2f m/s, "
          "absolute p50 / p90 %.2f / %.2f m/s, accelerations outside the bounds %.1f %%, "
          "p90 |a| %.2f m/s^2" % (len(gaps), percentile(gaps, 10), percentile(gaps, 50),
                                  percentile(gaps, 90), percentile(absolute, 50),
                                  percentile(absolute, 90), 100.0 * outside,
                                  percentile([abs(a) for a in accelerations], 90)))


if __name__ == "__main__":
    main()
