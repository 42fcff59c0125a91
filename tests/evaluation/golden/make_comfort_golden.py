#!/usr/bin/python3
"""Golden vectors for tests/evaluation/comfort_golden_test.cc, made by SciPy.

Savitzky-Golay outputs of scipy.signal.savgol_filter (mode 'interp') on a non-polynomial signal for
the windows / orders / derivatives nuPlan uses and a few more, and nuPlan's six comfort series
(nuplan/planning/metrics/utils/state_extractors.py, ego_is_comfortable.py: extract_ego_acceleration,
extract_ego_jerk, extract_ego_yaw_rate, approximate_derivatives, phase_unwrap, every step rounded
to 8 decimals) for non-polynomial accelerations and a heading with two kinks that crosses +-pi.

Debian: apt-get install python3-scipy; then
  tests/evaluation/golden/make_comfort_golden.py > tests/evaluation/golden/comfort_golden.json
The test reads the committed JSON; it needs no SciPy.
"""
import json
import sys

import numpy as np
import scipy
from scipy.signal import savgol_filter

REAR_AXLE_TO_CENTER = 1.461  # Pacifica: 5.176 / 2 - 1.127
BOUNDS = [  # ego_is_comfortable's order
    ("lon_acceleration", -4.05, 2.40),
    ("lat_acceleration", -4.89, 4.89),
    ("lon_jerk", -4.13, 4.13),
    ("jerk", -8.37, 8.37),
    ("yaw_rate", -0.95, 0.95),
    ("yaw_acceleration", -1.93, 1.93),
]


def phase_unwrap(headings):
    adjustments = np.zeros_like(headings)
    adjustments[1:] = np.cumsum(np.round(np.diff(headings) / (2.0 * np.pi)))
    return headings - 2.0 * np.pi * adjustments


def approximate_derivatives(y, x, window_length=5, poly_order=2, deriv_order=1):
    window_length = min(window_length, len(x))
    assert poly_order < window_length
    dx = np.diff(x)
    assert (dx > 0).all()
    return savgol_filter(y, polyorder=poly_order, window_length=window_length,
                         deriv=deriv_order, delta=dx.mean())


def smooth_acceleration(a):
    return np.round(savgol_filter(a, polyorder=2, window_length=min(8, len(a))), 8)


def comfort_series(t_us, heading, ax, ay, yaw_rate, yaw_acc):
    t_s = t_us / 1e6
    # DynamicCarState.center_acceleration_2d: rear-axle acceleration + (d, 0) * omega^2 + (d, 0) * alpha.
    center_x = ax + REAR_AXLE_TO_CENTER * yaw_rate**2 + REAR_AXLE_TO_CENTER * yaw_acc
    center_y = ay
    magnitude = np.hypot(ax, ay)
    lon = smooth_acceleration(center_x)
    lat = smooth_acceleration(center_y)
    lon_jerk = np.round(approximate_derivatives(lon, t_s, 15, 2, 1), 8)
    jerk = np.round(approximate_derivatives(smooth_acceleration(magnitude), t_s, 15, 2, 1), 8)
    unwrapped = phase_unwrap(heading)
    yaw_rate_s = np.round(approximate_derivatives(unwrapped, t_s, deriv_order=1, poly_order=2), 8)
    yaw_acc_s = np.round(approximate_derivatives(unwrapped, t_s, deriv_order=2, poly_order=3), 8)
    return {"lon_acceleration": lon, "lat_acceleration": lat, "lon_jerk": lon_jerk, "jerk": jerk,
            "yaw_rate": yaw_rate_s, "yaw_acceleration": yaw_acc_s}


def comfort_case(name, n, accel_scale, yaw_scale):
    i = np.arange(n)
    t_us = (100000 * i + ((i * 7919) % 11 - 5) * (i > 0)).astype(np.int64)  # jittered 0.1 s
    t = t_us / 1e6
    ax = accel_scale * (1.1 * np.sin(2.3 * t) + 0.45 * np.sin(6.1 * t + 0.3) + 0.2 * t / 15.0)
    ay = accel_scale * 0.6 * np.cos(1.7 * t)
    yaw_rate = 0.25 * np.sin(0.8 * t)
    yaw_acc = 0.2 * np.cos(0.8 * t)
    # Straight until 5 s, turning at yaw_scale rad/s until 9 s, straight again: two kinks; from 2.9 rad
    # the heading crosses pi and is stored wrapped into [-pi, pi).
    turned = yaw_scale * np.clip(t - 5.0, 0.0, 4.0)
    heading = np.mod(2.9 + turned + np.pi, 2.0 * np.pi) - np.pi
    series = comfort_series(t_us, heading, ax, ay, yaw_rate, yaw_acc)
    first_violation = ""
    for key, lo, hi in BOUNDS:
        if not np.all((series[key] > lo) & (series[key] < hi)):
            first_violation = key
            break
    case = {"name": name, "time_us": t_us.tolist(), "heading": heading.tolist(), "ax": ax.tolist(),
            "ay": ay.tolist(), "state_yaw_rate": yaw_rate.tolist(),
            "state_yaw_acceleration": yaw_acc.tolist(),
            "score": 0.0 if first_violation else 1.0, "first_violation": first_violation}
    case.update({key: value.tolist() for key, value in series.items()})
    return case


def savgol_cases():
    n, delta = 40, 0.1
    t = np.arange(n) * delta
    x = np.sin(1.3 * t) + 0.2 * np.exp(0.1 * t) + 0.05 * (np.arange(n) % 7)  # not a polynomial
    cases = []
    for window, order, deriv in [(5, 2, 0), (5, 2, 1), (5, 3, 2), (8, 2, 0), (15, 2, 1), (7, 3, 1),
                                 (8, 3, 2), (6, 2, 1)]:
        y = savgol_filter(x, window_length=window, polyorder=order, deriv=deriv, delta=delta)
        cases.append({"window": window, "order": order, "deriv": deriv, "delta": delta,
                      "x": x.tolist(), "y": y.tolist()})
    return cases


def main():
    golden = {
        "generator": "tests/evaluation/golden/make_comfort_golden.py, scipy " + scipy.__version__
                     + ", numpy " + np.__version__,
        "savgol": savgol_cases(),
        "comfort": [comfort_case("curve_with_kinks", 150, 1.0, 0.35),
                    comfort_case("short_series", 12, 1.0, 0.35),
                    comfort_case("harsh", 150, 3.0, 0.35),
                    comfort_case("sharp_turn", 150, 1.0, 1.0)],
    }
    json.dump(golden, sys.stdout, indent=None)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
