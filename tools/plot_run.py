#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Plots of a driftlab run folder (matplotlib, headless).

    python3 tools/plot_run.py RUN_DIR      (or: driftlab plot RUN_DIR)

Writes into RUN_DIR:
  errors.png        x, y and heading error of every estimate over time, with
                    the ±2σ band of each estimate that keeps a covariance;
  nees.png          NEES over time with its two-sided 95% chi-square band
                    for 3 degrees of freedom, [0.216, 9.348];
  trajectories.png  truth and every estimate over the map's outline.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# χ²(3) quantiles at 0.025 and 0.975.
NEES_BAND = (0.2158, 9.3484)
PLOTS = ("errors.png", "nees.png", "trajectories.png")
COLOURS = ["#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#17becf"]  # as the snapshots


def wrap(angle):
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def load(run_dir):
    with open(os.path.join(run_dir, "trajectory.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(run_dir, "metrics.json")) as f:
        metrics = json.load(f)
    segments = []
    map_path = os.path.join(run_dir, "map.csv")
    if os.path.exists(map_path):
        with open(map_path, newline="") as f:
            segments = [tuple(float(v) for v in row.values()) for row in csv.DictReader(f)]
    return rows, metrics, segments


def column(rows, name):
    return [float(r[name]) if r[name] != "" else float("nan") for r in rows]


def save(fig, run_dir, name):
    """Writes the figure beside its final name, then renames: never a half-written PNG."""
    path = os.path.join(run_dir, name)
    fig.savefig(path + ".partial.png", dpi=80)
    plt.close(fig)
    os.replace(path + ".partial.png", path)


def main(argv):
    if len(argv) != 2:
        print("usage: plot_run.py RUN_DIR", file=sys.stderr)
        return 2
    run_dir = argv[1]
    if not os.path.isdir(run_dir):
        print("driftlab plot: %s: not a folder" % run_dir, file=sys.stderr)
        return 2
    try:
        rows, metrics, segments = load(run_dir)
        plot(run_dir, rows, metrics, segments)
    except FileNotFoundError as e:
        print("driftlab plot: %s: not a run folder (no %s)" % (run_dir, os.path.basename(e.filename or "")), file=sys.stderr)
        return 2
    except (OSError, ValueError, KeyError, IndexError, TypeError, csv.Error) as e:
        # json.JSONDecodeError is a ValueError; a missing column is a KeyError.
        what = "no column or key %s" % e if isinstance(e, KeyError) else str(e)
        print("driftlab plot: %s: not a run folder driftlab wrote: %s" % (run_dir, what), file=sys.stderr)
        return 2
    claim(run_dir, PLOTS)
    for name in PLOTS:
        print(os.path.join(run_dir, name))
    return 0


def claim(run_dir, names):
    """Lists the plots in the folder's .driftlab marker, so that driftlab may
    still replace the run folder it wrote (a folder holding files its marker
    does not list is the user's, and refused)."""
    marker = os.path.join(run_dir, ".driftlab")
    if not os.path.isfile(marker):
        return
    with open(marker) as f:
        lines = f.read().splitlines()
    missing = [n for n in names if n not in lines]
    if missing:
        with open(marker + ".partial", "w") as f:
            f.write("\n".join(lines + missing) + "\n")
        os.replace(marker + ".partial", marker)


def plot(run_dir, rows, metrics, segments):
    if not rows:
        raise ValueError("trajectory.csv holds no records")
    if "truth_x_m" not in rows[0]:
        raise ValueError("trajectory.csv holds no truth to plot errors against (a replay without truth)")
    names = list(metrics["estimators"].keys())
    t = column(rows, "t_s")
    truth = {k: column(rows, "truth_" + k) for k in ("x_m", "y_m", "theta_rad")}
    title = "%s, seed %d" % (metrics["scenario"], metrics["seed"])

    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, name in enumerate(names):
        colour = COLOURS[i % len(COLOURS)]
        has_cov = (name + "_cov_xx_m2") in rows[0]
        errors = [
            [e - g for e, g in zip(column(rows, name + "_x_m"), truth["x_m"])],
            [e - g for e, g in zip(column(rows, name + "_y_m"), truth["y_m"])],
            [wrap(e - g) for e, g in zip(column(rows, name + "_theta_rad"), truth["theta_rad"])],
        ]
        variances = ["_cov_xx_m2", "_cov_yy_m2", "_cov_thetatheta_rad2"]
        for axis, (ax, err) in enumerate(zip(axes, errors)):
            ax.plot(t, err, color=colour, linewidth=1.0, label=name)
            if has_cov:
                sigma2 = [2.0 * math.sqrt(max(v, 0.0)) for v in column(rows, name + variances[axis])]
                ax.fill_between(t, [-s for s in sigma2], sigma2, color=colour, alpha=0.15, linewidth=0)
    for ax, label in zip(axes, ["x error (m)", "y error (m)", "heading error (rad)"]):
        ax.set_ylabel(label)
        ax.axhline(0.0, color="black", linewidth=0.5)
        ax.grid(alpha=0.3)
    axes[0].set_title(title + ": error against truth, shaded ±2σ")
    axes[0].legend(loc="upper left", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    save(fig, run_dir, "errors.png")

    fig, ax = plt.subplots(figsize=(9, 4))
    for i, name in enumerate(names):
        if (name + "_nees") in rows[0]:
            ax.plot(t, column(rows, name + "_nees"), color=COLOURS[i % len(COLOURS)], linewidth=1.0, label=name)
    ax.axhspan(*NEES_BAND, color="grey", alpha=0.15, label="95% band, χ²(3)")
    ax.axhline(3.0, color="black", linewidth=0.5)
    ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("NEES")
    ax.set_title(title + ": normalized estimation error squared")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, run_dir, "nees.png")

    fig, ax = plt.subplots(figsize=(8, 8))
    for x1, y1, x2, y2 in segments:
        ax.plot([x1, x2], [y1, y2], color="#46464e", linewidth=1.0)
    ax.plot(truth["x_m"], truth["y_m"], color="black", linewidth=1.5, label="truth")
    for i, name in enumerate(names):
        ax.plot(column(rows, name + "_x_m"), column(rows, name + "_y_m"), color=COLOURS[i % len(COLOURS)],
                linewidth=1.0, label=name)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title + ": trajectories in the map frame")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, run_dir, "trajectories.png")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
