#!/usr/bin/python3
"""Golden LQR commands for tests/evaluation/lqr_golden_test.cc, computed independently in numpy.

Replicates nuPlan's LQR tracker as docs/nuplan_metrics.md section 1.4 states it (lqr.py and
tracker_utils.py: the regularised least-squares fits solved with pinv, as nuPlan solves them, where
the C++ tracker solves banded normal equations) for an accelerating reference whose curvature
varies, with the ego off the reference in position, heading, speed and steering.
  tests/evaluation/golden/make_lqr_golden.py > tests/evaluation/golden/lqr_golden.json
"""
import json
import sys

import numpy as np

DT = 0.1  # discretization_time
HORIZON = 10  # tracking_horizon
Q_LON, R_LON = 10.0, 1.0
Q_LAT, R_LAT = np.diag([1.0, 10.0, 0.0]), 1.0
JERK_PENALTY, CURVATURE_RATE_PENALTY, INITIAL_CURVATURE_PENALTY = 1e-4, 1e-2, 1e-10
STOP_GAIN, STOP_VELOCITY = 0.5, 0.2
WHEEL_BASE = 3.089


def wrap(a):  # into (-pi, pi]
    return -(np.mod(-a + np.pi, 2.0 * np.pi) - np.pi)


def reference_trajectory(duration=8.0):
    """Poses every 0.1 s of v(t) = 6 + 1.2 t + 0.3 sin 2t, kappa(t) = 0.02 + 0.03 sin 0.9t."""
    fine = 1000
    t = np.linspace(0.0, duration, int(duration / DT) * fine + 1)
    h = t[1] - t[0]
    v = 6.0 + 1.2 * t + 0.3 * np.sin(2.0 * t)
    kappa = 0.02 + 0.03 * np.sin(0.9 * t)
    heading = 0.4 + np.concatenate([[0.0], np.cumsum(0.5 * h * (v[1:] * kappa[1:] + v[:-1] * kappa[:-1]))])
    x = 10.0 + np.concatenate([[0.0], np.cumsum(0.5 * h * (v[1:] * np.cos(heading[1:]) + v[:-1] * np.cos(heading[:-1])))])
    y = -5.0 + np.concatenate([[0.0], np.cumsum(0.5 * h * (v[1:] * np.sin(heading[1:]) + v[:-1] * np.sin(heading[:-1])))])
    idx = np.arange(0, len(t), fine)
    return np.stack([x[idx], y[idx], heading[idx]], axis=1)


def fit_velocity(poses):
    disp = np.diff(poses[:, :2], axis=0)  # M displacements
    m = len(disp)
    th = poses[:m, 2]
    a = np.zeros((2 * m, m))
    for k in range(m):
        a[2 * k, 0], a[2 * k + 1, 0] = DT * np.cos(th[k]), DT * np.sin(th[k])
        for j in range(k):  # a_j, j < k
            a[2 * k, j + 1], a[2 * k + 1, j + 1] = DT * DT * np.cos(th[k]), DT * DT * np.sin(th[k])
    d = np.zeros((m - 2, m - 1))
    for i in range(m - 2):
        d[i, i], d[i, i + 1] = -1.0, 1.0
    r = np.hstack([np.zeros((m - 2, 1)), d])
    z = np.linalg.pinv(a.T @ a + JERK_PENALTY * r.T @ r) @ a.T @ disp.reshape(-1)
    return z[0] + np.concatenate([[0.0], np.cumsum(z[1:] * DT)])


def fit_curvature(poses, velocity):
    dth = wrap(np.diff(poses[:, 2]))
    m = len(dth)
    a = np.zeros((m, m))
    for k in range(m):
        a[k, 0] = velocity[k] * DT
        for j in range(k):
            a[k, j + 1] = velocity[k] * DT * DT
    reg = np.diag([INITIAL_CURVATURE_PENALTY] + [CURVATURE_RATE_PENALTY] * (m - 1))
    z = np.linalg.pinv(a.T @ a + reg) @ a.T @ dth
    return z[0] + np.concatenate([[0.0], np.cumsum(z[1:] * DT)])


def track(t, ego, poses):
    """ego = (x, y, heading, v, steering) at the rear axle; poses at 0.1 s from time 0."""
    times = np.arange(len(poses)) * DT
    xr = np.interp(t, times, poses[:, 0])
    yr = np.interp(t, times, poses[:, 1])
    k = min(int(np.floor(t / DT)), len(poses) - 2)
    w = (t - times[k]) / DT
    thr = poses[k, 2] + w * wrap(poses[k + 1, 2] - poses[k, 2])
    x, y, th, v0, delta = ego
    e_y = -(x - xr) * np.sin(thr) + (y - yr) * np.cos(thr)
    e_th = wrap(th - thr)
    velocity = fit_velocity(poses)
    curvature = fit_curvature(poses, velocity)
    m = len(velocity)
    v_ref = np.interp(t + HORIZON * DT, times[:m], velocity)
    kappa_ref = np.interp(t + DT * np.arange(HORIZON), times[:m], curvature)
    if v_ref <= STOP_VELOCITY and v0 <= STOP_VELOCITY:
        return -STOP_GAIN * (v0 - v_ref), 0.0, velocity, curvature
    b_lon = HORIZON * DT
    accel = -(b_lon * Q_LON / (b_lon * Q_LON * b_lon + R_LON)) * (v0 - v_ref)
    a_mat, b_vec, g = np.eye(3), np.zeros(3), np.zeros(3)
    for i in range(HORIZON):
        vk = v0 + i * accel * DT
        ak = np.eye(3)
        ak[0, 1] = vk * DT
        ak[1, 2] = vk * DT / WHEEL_BASE
        gk = np.array([0.0, -vk * kappa_ref[i] * DT, 0.0])
        a_mat = ak @ a_mat
        b_vec = ak @ b_vec + np.array([0.0, 0.0, DT])
        g = ak @ g + gk
    e = a_mat @ np.array([e_y, e_th, delta]) + g
    e[1], e[2] = wrap(e[1]), wrap(e[2])
    steering_rate = -(b_vec @ Q_LAT @ e) / (b_vec @ Q_LAT @ b_vec + R_LAT)
    return accel, steering_rate, velocity, curvature


def main():
    poses = reference_trajectory()
    cases = []
    for t, offset in [(0.0, (0.4, 0.05, 0.5, 0.03)), (0.35, (-0.3, -0.04, -0.8, -0.02)),
                      (2.0, (0.0, 0.0, 0.0, 0.0))]:
        times = np.arange(len(poses)) * DT
        xr, yr = np.interp(t, times, poses[:, 0]), np.interp(t, times, poses[:, 1])
        k = min(int(np.floor(t / DT)), len(poses) - 2)
        thr = poses[k, 2] + (t - times[k]) / DT * wrap(poses[k + 1, 2] - poses[k, 2])
        lateral, dth, dv, delta = offset
        ego = (xr - lateral * np.sin(thr), yr + lateral * np.cos(thr), thr + dth,
               6.0 + 1.2 * t + 0.3 * np.sin(2.0 * t) + dv, delta)
        accel, steering_rate, velocity, curvature = track(t, ego, poses)
        cases.append({"time": t, "ego": list(ego), "acceleration": accel,
                      "steering_rate": steering_rate, "velocity_profile": velocity.tolist(),
                      "curvature_profile": curvature.tolist()})
    json.dump({"generator": "tests/evaluation/golden/make_lqr_golden.py, numpy " + np.__version__,
               "dt": DT, "poses": poses.tolist(), "cases": cases}, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
