# SPDX-License-Identifier: Apache-2.0
"""What a run and a sweep give back, from memory or from the folders the command line writes."""
import csv
import json
import math
import os

import numpy as np

__all__ = ["Estimate", "RunResult", "ScoreResult", "SweepResult", "Verdict", "open_run", "open_sweep"]

_COVARIANCE_COLUMNS = (("xx_m2", 0, 0), ("xy_m2", 0, 1), ("xtheta_m_rad", 0, 2),
                       ("yy_m2", 1, 1), ("ytheta_m_rad", 1, 2), ("thetatheta_rad2", 2, 2))


class Verdict:
    """One bound judged: `expect:` of a run, or `expect_sweep:` of a sweep."""

    def __init__(self, fields):
        self.fields = dict(fields)
        self.estimator = fields.get("estimator", fields.get("estimate"))
        self.metric = fields.get("metric") or fields.get("name")
        self.value = fields.get("value")
        self.min = fields.get("min")
        self.max = fields.get("max")
        self.passed = bool(fields.get("passed"))

    def __repr__(self):
        bound = " and ".join(f"{op} {v:g}" for op, v in ((">=", self.min), ("<=", self.max)) if v is not None)
        value = "nan" if self.value is None else f"{self.value:.6g}"
        return (f"<Verdict {self.estimator}.{self.metric} = {value}, expected {bound}: "
                f"{'held' if self.passed else 'missed'}>")


class Estimate:
    """One estimator's output over a run, at the record instants (map frame, m and rad).

    poses: (N, 3) array of x_m, y_m, theta_rad; covariances: (N, 3, 3) or None
    for an estimator that keeps none; nees: (N,) or None; metrics: its scores
    against the truth (metrics.json's), by name.
    """

    def __init__(self, name, t_s, poses, covariances, nees, metrics):
        self.name = name
        self.t_s = t_s
        self.poses = poses
        self.covariances = covariances
        self.nees = nees
        self.metrics = metrics

    def __repr__(self):
        return f"<Estimate {self.name}: {len(self.t_s)} records, ate_rmse_m {self.metrics.get('ate_rmse_m', math.nan):.4g}>"


class RunResult:
    """A run or a replay: the truth and each estimate as arrays, their metrics, the verdicts, the hash.

    t_s: (N,) record times; truth: (N, 3) the true pose then (NaN-free; a
    replay without truth has none: an empty array); estimates: by name;
    metrics: {estimator: {metric: value}}; verdicts: the `expect:` bounds,
    judged; passed: every bound held, no estimate went non-finite, the robot
    did not tip; hash: the trajectories' hash as an int (hash_hex: as the
    command line prints it); folder: the run folder, when one was written or
    read; summary: the whole metrics.json.
    """

    def __init__(self, summary, t_s, truth, estimates, folder=None):
        self.summary = summary
        self.scenario = summary["scenario"]
        self.seed = summary["seed"]
        self.hash_hex = summary["trajectory_hash"]
        self.hash = int(self.hash_hex, 16)
        self.sim_time_s = summary["sim_time_s"]
        self.wall_time_s = summary["wall_time_s"]
        self.t_s = t_s
        self.truth = truth
        self.estimates = estimates
        self.metrics = {name: dict(metrics) for name, metrics in summary["estimators"].items()}
        self.verdicts = [Verdict(v) for v in summary["expectations"]]
        self.passed = bool(summary["passed"])
        self.events = summary.get("events", [])
        self.goals = summary.get("goals", [])
        self.folder = folder

    def __repr__(self):
        held = sum(v.passed for v in self.verdicts)
        return (f"<RunResult {self.scenario} seed {self.seed}: {len(self.t_s)} records, hash {self.hash_hex}, "
                f"{held} of {len(self.verdicts)} bounds held, {'passed' if self.passed else 'FAILED'}>")


def _from_memory(d, folder):
    summary = json.loads(d["metrics_json"])
    estimates = {}
    for name, e in d["estimates"].items():
        estimates[name] = Estimate(name, e["t_s"], e["poses"], e["covariances"], e["nees"],
                                   summary["estimators"].get(name, {}))
    return RunResult(summary, d["t_s"], d["truth"], estimates, folder)


def _column_table(path):
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        values = np.array([[float(x) if x != "" else math.nan for x in row] for row in rows], dtype=float)
    if values.size == 0:
        values = values.reshape(0, len(header))
    return {name: values[:, i] for i, name in enumerate(header)}


def open_run(folder) -> "RunResult":
    """The run (or replay) folder the command line (or run(out=...)) wrote, as a RunResult.

    Its arrays are read from trajectory.csv: positions to 1e-9 m, as written.
    A folder that is not a finished run (no metrics.json: a failed run's
    DIR.failed, a run in progress) is a ValueError.
    """
    folder = os.fspath(folder)
    metrics_file = os.path.join(folder, "metrics.json")
    if not os.path.isfile(metrics_file):
        failed = os.path.join(folder, "error.json")
        why = "a failed run's folder" if os.path.isfile(failed) else "not a finished run folder"
        raise ValueError(f"{folder}: has no metrics.json: {why}")
    with open(metrics_file) as f:
        summary = json.load(f)
    columns = _column_table(os.path.join(folder, "trajectory.csv"))
    t_s = columns["t_s"]
    truth = np.column_stack([columns.get(f"truth_{a}", np.full(len(t_s), math.nan))
                             for a in ("x_m", "y_m", "theta_rad")])
    estimates = {}
    for name, metrics in summary["estimators"].items():
        poses = np.column_stack([columns[f"{name}_{a}"] for a in ("x_m", "y_m", "theta_rad")])
        covariances = nees = None
        if f"{name}_cov_xx_m2" in columns:
            covariances = np.zeros((len(t_s), 3, 3))
            for column, r, c in _COVARIANCE_COLUMNS:
                covariances[:, r, c] = covariances[:, c, r] = columns[f"{name}_cov_{column}"]
            nees = columns.get(f"{name}_nees")
        estimates[name] = Estimate(name, t_s, poses, covariances, nees, metrics)
    return RunResult(summary, t_s, truth, estimates, folder)


class SweepResult:
    """A sweep: every run's row, the statistics per combination, and the `expect_sweep:` verdicts.

    runs: one dict a run (sweep.csv's row: seed, status, passed, the hash and
    every estimator's metrics, as numbers); combinations: sweep.json's
    statistics per grid combination (rates with their Wilson intervals,
    metric means with their t intervals, medians, percentiles); verdicts:
    the bounds, judged as `driftlab sweep --check` judges them (empty when
    the scenario states none); passed: every bound held (None: none
    judged); errors: the runs that ended in an error; exit_code: what the
    command line would have exited with; folder: the sweep folder.
    """

    def __init__(self, folder, exit_code=None):
        self.folder = folder
        with open(os.path.join(folder, "sweep.json")) as f:
            self.summary = json.load(f)
        self.scenario = self.summary["scenario"]
        self.combinations = self.summary["combinations"]
        self.verdicts = [Verdict(v) for v in self.summary.get("expect_sweep", [])]
        self.passed = self.summary.get("expect_sweep_passed")
        self.runs = []
        with open(os.path.join(folder, "sweep.csv"), newline="") as f:
            for row in csv.DictReader(f):
                self.runs.append({k: _number(k, v) for k, v in row.items()})
        self.errors = [r for r in self.runs if str(r.get("status", "")).startswith("error")]
        self.exit_code = exit_code

    def metric(self, estimator, metric):
        """That metric of every run, in run order, as an array (NaN where a run has none)."""
        key = f"{estimator}.{metric}"
        if self.runs and key not in self.runs[0]:
            raise KeyError(f"no column {key!r} in {self.folder}/sweep.csv")
        return np.array([r[key] if isinstance(r[key], float) else math.nan for r in self.runs], dtype=float)

    def __repr__(self):
        verdict = "no bounds" if self.passed is None else ("passed" if self.passed else "FAILED")
        return f"<SweepResult {self.scenario}: {len(self.runs)} runs, {len(self.errors)} errors, {verdict}>"


_TEXT_COLUMNS = {"status", "trajectory_hash", "error"}


def _number(key, value):
    if key in _TEXT_COLUMNS or key.endswith(".status"):
        return value
    if value is None or value == "":  # an error row has no metrics
        return math.nan
    try:
        return float(value) if any(c in value for c in ".eEn") else int(value)
    except ValueError:
        return value


def open_sweep(folder) -> "SweepResult":
    """The sweep folder the command line (or sweep(out=...)) wrote, as a SweepResult."""
    folder = os.fspath(folder)
    if not os.path.isfile(os.path.join(folder, "sweep.json")):
        partial = folder.rstrip("/") + ".partial"
        why = f" (an unfinished sweep is in {partial})" if os.path.isdir(partial) else ""
        raise ValueError(f"{folder}: has no sweep.json: not a finished sweep folder{why}")
    return SweepResult(folder)


class ScoreResult:
    """What driftlab.score() gives: `driftlab score --json`'s summary.

    scores: by estimate, its matched and unmatched poses, alignment, evo's
    APE and RPE statistics (ape_translation_m: rmse, mean, median, std, min,
    max) and driftlab's metrics; verdicts: the `expect` file's bounds,
    judged; passed: every bound held (the command's exit 0).
    """

    def __init__(self, summary):
        self.summary = summary
        self.scores = {s["name"]: s for s in summary["scores"]}
        self.verdicts = [Verdict(v) for v in summary["expectations"]]
        self.passed = bool(summary["passed"])

    def __repr__(self):
        return f"<ScoreResult {sorted(self.scores)}: {'passed' if self.passed else 'FAILED'}>"
