#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""driftlab's alignment and APE/RPE against an independent NumPy implementation.

Umeyama's least squares in a few lines of NumPy, evo's APE (position
distance, heading difference) and RPE (E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) over
pairs picked on the truth by frames or by metres), on seeded random
trajectories, with and without scale; every figure must agree to 1e-9.
Usage: alignment_reference_test.py ALIGNMENT_PROBE
"""
import subprocess
import sys

import numpy as np

TOLERANCE = 1e-9


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def umeyama(frm, to, with_scale):
    mu_f, mu_t = frm.mean(axis=0), to.mean(axis=0)
    a, b = frm - mu_f, to - mu_t
    var_f = (a ** 2).sum(axis=1).mean()
    sigma = b.T @ a / len(frm)
    u, d, vt = np.linalg.svd(sigma)
    s = np.eye(2)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s[1, 1] = -1
    r = u @ s @ vt
    c = np.trace(np.diag(d) @ s) / var_f if with_scale else 1.0
    return c, r, mu_t - c * r @ mu_f


def se2(p):
    c, s = np.cos(p[2]), np.sin(p[2])
    return np.array([[c, -s, p[0]], [s, c, p[1]], [0, 0, 1]])


def statistics(e):
    e = np.asarray(e)
    if e.size == 0:
        return dict(count=0, rmse=0, mean=0, median=0, std=0, min=0, max=0, sse=0)
    return dict(count=e.size, rmse=np.sqrt(np.mean(e ** 2)), mean=e.mean(), median=np.median(e), std=e.std(),
                min=e.min(), max=e.max(), sse=np.sum(e ** 2))


def pairs(truth, delta, unit):
    if unit == "frames":
        ids = list(range(0, len(truth), int(delta)))
    else:
        ids, path = [], 0.0
        for i in range(len(truth)):
            if i > 0:
                path += np.linalg.norm(truth[i, :2] - truth[i - 1, :2])
            if path >= delta:
                ids.append(i)
                path = 0.0
    return list(zip(ids, ids[1:]))


def reference(truth, estimate, how, delta, unit):
    if how in ("se2", "sim2"):
        c, r, t = umeyama(estimate[:, :2], truth[:, :2], how == "sim2")
    else:
        c, r, t = 1.0, np.eye(2), np.zeros(2)
    rotation = np.arctan2(r[1, 0], r[0, 0])
    aligned = np.column_stack([(c * (r @ estimate[:, :2].T)).T + t, wrap(estimate[:, 2] + rotation)])
    out = dict(scale=c, rotation=rotation, tx=t[0], ty=t[1])
    ape_t = np.linalg.norm(truth[:, :2] - aligned[:, :2], axis=1)
    ape_r = np.abs(wrap(aligned[:, 2] - truth[:, 2]))
    rpe_t, rpe_r = [], []
    for i, j in pairs(truth, delta, unit):
        e = np.linalg.inv(np.linalg.inv(se2(truth[i])) @ se2(truth[j])) @ (np.linalg.inv(se2(aligned[i])) @ se2(aligned[j]))
        rpe_t.append(np.hypot(e[0, 2], e[1, 2]))
        rpe_r.append(abs(np.arctan2(e[1, 0], e[0, 0])))
    for name, errors in (("ape_t", ape_t), ("ape_r", ape_r), ("rpe_t", rpe_t), ("rpe_r", rpe_r)):
        for key, value in statistics(errors).items():
            out[f"{name}_{key}"] = value
    return out


def main():
    probe = sys.argv[1]
    rng = np.random.default_rng(20261223)
    failures, checked = [], 0
    for trial in range(30):
        n = int(rng.integers(20, 400))
        steps = np.column_stack([rng.normal(0.3, 0.1, n), rng.normal(0, 0.05, n), rng.normal(0, 0.2, n)])
        truth = np.zeros((n, 3))
        for i in range(1, n):
            truth[i] = (se2(truth[i - 1]) @ np.array([steps[i, 0], steps[i, 1], 1.0]))[:2].tolist() + [wrap(truth[i - 1, 2] + steps[i, 2])]
        # The estimate: the truth in another frame (and scale), with noise that grows.
        scale, angle, shift = rng.uniform(0.5, 2.0), rng.uniform(-np.pi, np.pi), rng.normal(0, 5, 2)
        r = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        positions = (scale * (r @ truth[:, :2].T)).T + shift + rng.normal(0, 0.05, (n, 2)).cumsum(axis=0) * 0.1
        estimate = np.column_stack([positions, wrap(truth[:, 2] + angle + rng.normal(0, 0.02, n))])
        how = ("none", "se2", "sim2")[trial % 3]
        delta, unit = ((1, "frames"), (5, "frames"), (1.0, "metres"), (2.5, "metres"))[trial % 4]
        text = "\n".join(" ".join(f"{v:.17g}" for v in (*truth[i], *estimate[i])) for i in range(n))
        answer = subprocess.run([probe, how, str(delta), unit], input=text, capture_output=True, text=True, check=True).stdout.split()
        got = {answer[k]: float(answer[k + 1]) for k in range(0, len(answer), 2)}
        want = reference(truth, estimate, how, delta, unit)
        for key, value in want.items():
            checked += 1
            if key == "rotation":
                difference = abs(wrap(got[key] - value))
            else:
                difference = abs(got[key] - value)
            if not difference <= TOLERANCE * max(1.0, abs(value)):
                failures.append(f"trial {trial} ({how}, {delta} {unit}): {key} {got[key]!r} against NumPy's {value!r}")
    if failures:
        print(f"{len(failures)} of {checked} figures differ from NumPy's by more than {TOLERANCE}:\n  " + "\n  ".join(failures[:20]))
        return 1
    print(f"30 random trajectories (none, SE(2), Sim(2); RPE by frames and by metres): all {checked} figures agree with NumPy to {TOLERANCE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
