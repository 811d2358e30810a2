#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Plots of a driftlab run folder or sweep folder (matplotlib, headless).

    driftlab plot FOLDER [--format png|svg|pdf]
    (or: python3 plot_run.py FOLDER [--format ...])

Writes into a run folder:
  errors.FMT        x, y and heading error (wrapped to ±π) of every estimate
                    over time, with the ±2σ band of each estimate that keeps a
                    covariance;
  nees.FMT          NEES over time with its two-sided 95% chi-square band
                    for 3 degrees of freedom, [0.216, 9.348];
  trajectories.FMT  truth (wide, beneath) and every estimate over the map's outline.
Into a sweep folder:
  sweep_metrics.FMT   each metric's distribution over the seeds, per grid
                      combination and estimator (box: quartiles, whiskers:
                      5th and 95th percentiles, dots: every run);
  sweep_rates.FMT     success and convergence rates with their Wilson 95%
                      intervals, and each estimator's mean NEES against the
                      χ² band of a consistent estimator over the runs.
Estimators are told apart by line style and marker as well as colour.

    driftlab fit CONFIG --plot FILE.png
    (or: python3 plot_run.py --fit-residuals CSV --out FILE.png)

draws a fit's normalized window residuals (CSV kind,z,travelled_m,turned_rad)
against the model: a normal QQ plot of the distance and heading residuals
(on the diagonal when the model holds; tails bending away from it are heavy
tails), and each residual against its window's travel (distance) or turn
(heading), where a model that holds shows a band of constant width.
"""
import argparse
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
RUN_PLOTS = ("errors", "nees", "trajectories")
SWEEP_PLOTS = ("sweep_metrics", "sweep_rates")
COLOURS = ["#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#17becf"]  # as the snapshots
# A PNG whose text says driftlab wrote it is one driftlab may replace; a
# user's PNG of the same name is left alone (tools/output_file.h).
METADATA = {"png": {"Software": "driftlab"}}
# Overlapping estimates (dead reckoning two ways, say) stay apart in print and
# for readers who do not tell the colours apart.
STYLES = ["-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (3, 1, 1, 1, 1, 1))]
MARKERS = ["o", "s", "^", "D", "v", "P"]
# The sweep plot's metrics, when the sweep has finite values of them.
SWEEP_METRICS = ("ate_rmse_m", "final_position_error_m", "nees_mean", "ate_after_convergence_m", "convergence_time_s")


def style(i):
    return {"color": COLOURS[i % len(COLOURS)], "linestyle": STYLES[i % len(STYLES)]}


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


def save(fig, folder, name, fmt):
    """Writes the figure beside its final name, then renames: never a half-written file."""
    path = os.path.join(folder, name + "." + fmt)
    fig.savefig(path + ".partial." + fmt, dpi=80, format=fmt, metadata=METADATA.get(fmt))
    plt.close(fig)
    os.replace(path + ".partial." + fmt, path)


def plot_fit_residuals(csv_path, out):
    from statistics import NormalDist

    rows = list(csv.DictReader(open(csv_path)))
    kinds = [("range", "distance", "travelled_m", "window travel, m"), ("heading", "heading", "turned_rad", "window turn, rad")]
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    for row_axes, (kind, label, x_key, x_label) in zip(axes, kinds):
        z = sorted(float(r["z"]) for r in rows if r["kind"] == kind)
        qq, scatter = row_axes
        if not z:
            qq.set_title("%s: not fitted" % label)
            scatter.set_visible(False)
            continue
        n = len(z)
        normal = [NormalDist().inv_cdf((i + 0.5) / n) for i in range(n)]
        qq.plot(normal, z, ".", markersize=2, color=COLOURS[1])
        edge = max(abs(normal[0]), abs(normal[-1]))
        qq.plot([-edge, edge], [-edge, edge], "-", color="0.4", linewidth=1, label="the model (unit normal)")
        qq.set_xlabel("standard normal quantile")
        qq.set_ylabel("normalized residual z")
        qq.set_title("%s residuals: QQ plot (%d windows)" % (label, n))
        qq.legend(loc="upper left")
        xs = [float(r[x_key]) for r in rows if r["kind"] == kind]
        zs = [float(r["z"]) for r in rows if r["kind"] == kind]
        scatter.plot(xs, zs, ".", markersize=2, color=COLOURS[0])
        for level in (-3, -2, 2, 3):
            scatter.axhline(level, color="0.6", linewidth=0.8, linestyle=":" if abs(level) == 2 else "--")
        scatter.set_xlabel(x_label)
        scatter.set_ylabel("z")
        scatter.set_title("%s residuals against the window's motion (±2σ, ±3σ)" % label)
    fig.tight_layout()
    partial = out + ".partial.png"
    fig.savefig(partial, dpi=110, metadata=METADATA["png"])
    plt.close(fig)
    os.replace(partial, out)
    print(out)
    return 0


def main(argv):
    if len(argv) > 1 and argv[1] == "--fit-residuals":
        parser = argparse.ArgumentParser(prog="driftlab fit --plot")
        parser.add_argument("--fit-residuals", required=True)
        parser.add_argument("--out", required=True)
        args = parser.parse_args(argv[1:])
        return plot_fit_residuals(args.fit_residuals, args.out)
    parser = argparse.ArgumentParser(prog="driftlab plot", description="Plots of a run folder or a sweep folder")
    parser.add_argument("folder")
    parser.add_argument("--format", default="png", choices=("png", "svg", "pdf"))
    args = parser.parse_args(argv[1:])
    folder, fmt = args.folder, args.format
    if not os.path.isdir(folder):
        print("driftlab plot: %s: not a folder" % folder, file=sys.stderr)
        return 2
    sweep = os.path.exists(os.path.join(folder, "sweep.json"))
    kind = "sweep folder" if sweep else "run folder"
    files = [n + "." + fmt for n in (SWEEP_PLOTS if sweep else RUN_PLOTS)]
    refused = not_ours(folder, files)
    if refused:
        print("driftlab plot: %s: exists and is not a file driftlab wrote; refusing to replace it" % refused, file=sys.stderr)
        return 2
    try:
        if sweep:
            plot_sweep(folder, fmt, *load_sweep(folder))
        else:
            rows, metrics, segments = load(folder)
            plot(folder, fmt, rows, metrics, segments)
    except FileNotFoundError as e:
        print("driftlab plot: %s: not a %s (no %s)" % (folder, kind, os.path.basename(e.filename or "")), file=sys.stderr)
        return 2
    except (OSError, ValueError, KeyError, IndexError, TypeError, csv.Error) as e:
        # json.JSONDecodeError is a ValueError; a missing column is a KeyError.
        what = "no column or key %s" % e if isinstance(e, KeyError) else str(e)
        print("driftlab plot: %s: not a %s driftlab wrote: %s" % (folder, kind, what), file=sys.stderr)
        return 2
    claim(folder, files)
    for name in files:
        print(os.path.join(folder, name))
    return 0


def png_written_by_driftlab(path):
    """Whether a PNG's chunks before its image hold tEXt "Software: driftlab"
    (as sim/model/png_codec.cpp checks): a PNG of the user's is a PNG too."""
    with open(path, "rb") as f:
        head = f.read(64 << 10)
    if not head.startswith(b"\x89PNG\r\n\x1a\n"):
        return False
    at = 8
    while at + 8 <= len(head):
        length = int.from_bytes(head[at:at + 4], "big")
        kind = head[at + 4:at + 8]
        if kind in (b"IDAT", b"IEND"):
            return False
        if kind == b"tEXt" and head[at + 8:at + 8 + length] == b"Software\0driftlab":
            return True
        at += 12 + length
    return False


def not_ours(folder, names):
    """The first of the plots to write whose path holds something driftlab
    did not write (not in the folder's .driftlab marker, nor a PNG of
    driftlab's), or None: nothing of the user's is replaced."""
    marker = os.path.join(folder, ".driftlab")
    listed = set(open(marker).read().splitlines()) if os.path.isfile(marker) else set()
    for name in names:
        path = os.path.join(folder, name)
        if not os.path.lexists(path):
            continue
        if not os.path.isfile(path) or os.path.islink(path):
            return path
        if name not in listed and not (name.endswith(".png") and png_written_by_driftlab(path)):
            return path
    return None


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


def plot(run_dir, fmt, rows, metrics, segments):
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
        has_cov = (name + "_cov_xx_m2") in rows[0]
        errors = [
            [e - g for e, g in zip(column(rows, name + "_x_m"), truth["x_m"])],
            [e - g for e, g in zip(column(rows, name + "_y_m"), truth["y_m"])],
            [wrap(e - g) for e, g in zip(column(rows, name + "_theta_rad"), truth["theta_rad"])],
        ]
        variances = ["_cov_xx_m2", "_cov_yy_m2", "_cov_thetatheta_rad2"]
        for axis, (ax, err) in enumerate(zip(axes, errors)):
            ax.plot(t, err, linewidth=1.0, label=name, **style(i))
            if has_cov:
                sigma2 = [2.0 * math.sqrt(max(v, 0.0)) for v in column(rows, name + variances[axis])]
                band = [-s for s in sigma2], sigma2
                if axis == 2:  # a heading band past ±π says only "unknown"
                    band = [max(-math.pi, b) for b in band[0]], [min(math.pi, b) for b in band[1]]
                ax.fill_between(t, band[0], band[1], color=COLOURS[i % len(COLOURS)], alpha=0.15, linewidth=0,
                                label=name + " ±2σ" if axis == 0 else None)
    for ax, label in zip(axes, ["x error (m)", "y error (m)", "heading error (rad, wrapped to ±π)"]):
        ax.set_ylabel(label)
        ax.axhline(0.0, color="black", linewidth=0.5)
        ax.grid(alpha=0.3)
    axes[2].set_ylim(max(-math.pi, axes[2].get_ylim()[0]), min(math.pi, axes[2].get_ylim()[1]))
    axes[0].set_title(title + ": error against truth, shaded ±2σ")
    axes[0].legend(loc="upper left", fontsize=8, ncol=2)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    save(fig, run_dir, "errors", fmt)

    fig, ax = plt.subplots(figsize=(9, 4))
    for i, name in enumerate(names):
        if (name + "_nees") in rows[0]:
            ax.plot(t, column(rows, name + "_nees"), linewidth=1.0, label=name, **style(i))
    ax.axhspan(*NEES_BAND, color="grey", alpha=0.15, label="95% band of a consistent estimate, χ²(3)")
    ax.axhline(3.0, color="black", linewidth=0.5, label="3, its mean")
    ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("NEES")
    ax.set_title(title + ": normalized estimation error squared")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, run_dir, "nees", fmt)

    fig, ax = plt.subplots(figsize=(8, 8))
    for k, (x1, y1, x2, y2) in enumerate(segments):
        ax.plot([x1, x2], [y1, y2], color="#46464e", linewidth=1.0, label="map (walls, boxes)" if k == 0 else None)
    # Truth wide and pale, beneath: visible where an estimate lies on it.
    ax.plot(truth["x_m"], truth["y_m"], color="#bbbbbb", linewidth=5.0, solid_capstyle="round", zorder=1, label="truth")
    for i, name in enumerate(names):
        ax.plot(column(rows, name + "_x_m"), column(rows, name + "_y_m"), linewidth=1.2, zorder=2 + i, label=name,
                **style(i))
    ax.plot(truth["x_m"][:1], truth["y_m"][:1], "k>", markersize=8, zorder=10, label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title + ": trajectories in the map frame")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, run_dir, "trajectories", fmt)


def load_sweep(folder):
    with open(os.path.join(folder, "sweep.json")) as f:
        sweep = json.load(f)
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return sweep, rows


def combination_label(combination):
    values = combination["values"]
    return ", ".join("%s=%s" % (k.split(".")[-1], v) for k, v in values.items()) or "all runs"


def plot_sweep(folder, fmt, sweep, rows):
    combinations = sweep["combinations"]
    if not combinations:
        raise ValueError("sweep.json holds no combinations")
    names = list(combinations[0]["estimators"].keys())
    labels = [combination_label(c) for c in combinations]
    title = "%s, seeds %s" % (sweep["scenario"], sweep["plan"]["seeds"])

    def values(combination, name, metric):
        out = []
        for r in rows:
            if int(r["combination"]) == combination and r["status"] == "ok" and r.get(name + "." + metric, ""):
                v = float(r[name + "." + metric])
                if math.isfinite(v):
                    out.append(v)
        return out

    metrics = [m for m in SWEEP_METRICS
               if any(values(c, n, m) for c in range(len(combinations)) for n in names)]
    if not metrics:
        raise ValueError("sweep.csv holds no finite metric of a run that finished")
    width = 0.8 / max(1, len(names))
    fig, axes = plt.subplots(len(metrics), 1, figsize=(max(8, 1.6 * len(combinations) * max(1, len(names)) ** 0.5), 2.6 * len(metrics)),
                             squeeze=False)
    for ax, metric in zip(axes[:, 0], metrics):
        for i, name in enumerate(names):
            positions, data = [], []
            for c in range(len(combinations)):
                v = values(c, name, metric)
                if v:
                    positions.append(c + (i - (len(names) - 1) / 2) * width)
                    data.append(v)
            if not data:
                continue
            colour = COLOURS[i % len(COLOURS)]
            ax.boxplot(data, positions=positions, widths=width * 0.8, whis=(5, 95), showfliers=False,
                       patch_artist=True, boxprops={"facecolor": colour, "alpha": 0.25, "edgecolor": colour},
                       medianprops={"color": colour}, whiskerprops={"color": colour}, capprops={"color": colour})
            for p, v in zip(positions, data):
                ax.plot([p] * len(v), v, MARKERS[i % len(MARKERS)], color=colour, markersize=3, alpha=0.6,
                        label=name if p == positions[0] else None)
        if metric == "nees_mean":
            ax.axhline(3.0, color="black", linewidth=0.5)
        ax.set_ylabel(metric)
        ax.set_xticks(range(len(combinations)))
        ax.set_xticklabels(labels, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(title + ": each run's metric (box: quartiles; whiskers: 5th-95th percentile)")
    axes[0, 0].legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    save(fig, folder, "sweep_metrics", fmt)

    fig, (rates, nees) = plt.subplots(2, 1, figsize=(9, 7))
    plotted_rates = plotted_nees = False
    for i, name in enumerate(names):
        colour = COLOURS[i % len(COLOURS)]
        for key, marker_offset, what in (("success", 0, "thresholds held"), ("converged", 1, "converged")):
            points = [(c, comb["estimators"][name][key]) for c, comb in enumerate(combinations)
                      if key in comb["estimators"][name]]
            if not points:
                continue
            plotted_rates = True
            x = [c + (i - (len(names) - 1) / 2) * width + 0.05 * marker_offset for c, _ in points]
            y = [p["rate"] for _, p in points]
            low = [p["rate"] - p["wilson95"][0] for _, p in points]
            high = [p["wilson95"][1] - p["rate"] for _, p in points]
            rates.errorbar(x, y, yerr=[low, high], fmt=MARKERS[(i + 3 * marker_offset) % len(MARKERS)], color=colour,
                           capsize=3, label="%s: %s" % (name, what))
        points = [(c, comb["estimators"][name]["nees"]) for c, comb in enumerate(combinations)
                  if "nees" in comb["estimators"][name]]
        for c, n in points:
            plotted_nees = True
            x = c + (i - (len(names) - 1) / 2) * width
            band = n["band95"]
            nees.plot([x, x], band, color=colour, linewidth=6, alpha=0.2, solid_capstyle="butt")
            nees.plot([x], [n["mean"]], MARKERS[i % len(MARKERS)], color=colour,
                      label=name if c == points[0][0] else None)
    rates.set_ylim(-0.05, 1.05)
    rates.set_ylabel("rate over the seeds")
    rates.set_title(title + ": success and convergence with Wilson 95% intervals")
    nees.set_ylabel("mean NEES over the runs")
    nees.set_title("mean NEES (marker) against the 95% band of a consistent estimator over the runs (bar)")
    for ax, plotted in ((rates, plotted_rates), (nees, plotted_nees)):
        ax.set_xticks(range(len(combinations)))
        ax.set_xticklabels(labels, fontsize=8)
        ax.grid(alpha=0.3)
        if plotted:
            ax.legend(loc="best", fontsize=8)
        else:
            ax.text(0.5, 0.5, "none in this sweep", transform=ax.transAxes, ha="center", color="grey")
    fig.tight_layout()
    save(fig, folder, "sweep_rates", fmt)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
