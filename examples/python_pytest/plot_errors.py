# SPDX-License-Identifier: Apache-2.0
"""Runs a scenario from Python and plots each estimator's position error over
time, with the 2-sigma bound its covariance claims, from the arrays
driftlab.run returns.

    python3 plot_errors.py [SCENARIO] [OUT.png]     (default: quickstart, position_errors.png)
"""
import sys

import matplotlib

matplotlib.use("Agg")  # a file, not a window: runs on a CI runner as in a terminal
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import driftlab  # noqa: E402


def plot_position_errors(result, path):
    """One panel an estimator: |position error| (m) and, where it keeps a covariance, 2 sqrt(trace of its xy block)."""
    names = list(result.estimates)
    figure, axes = plt.subplots(len(names), 1, sharex=True, figsize=(8, 2.2 * len(names)), squeeze=False)
    for axis, name in zip(axes[:, 0], names):
        estimate = result.estimates[name]
        error_m = np.hypot(*(estimate.poses[:, :2] - result.truth[:, :2]).T)
        axis.plot(result.t_s, error_m, label="position error")
        if estimate.covariances is not None:
            bound_m = 2.0 * np.sqrt(np.trace(estimate.covariances[:, :2, :2], axis1=1, axis2=2))
            axis.plot(result.t_s, bound_m, "--", label="2 sigma (trace of the xy covariance)")
        axis.set_ylabel(f"{name}\n(m)")
        axis.legend(loc="upper left", fontsize="small")
    axes[-1, 0].set_xlabel("t (s)")
    figure.suptitle(f"{result.scenario}, seed {result.seed}: hash {result.hash_hex}")
    figure.tight_layout()
    figure.savefig(path, dpi=80)
    plt.close(figure)


if __name__ == "__main__":
    scenario = sys.argv[1] if len(sys.argv) > 1 else "quickstart"
    out = sys.argv[2] if len(sys.argv) > 2 else "position_errors.png"
    result = driftlab.run(scenario)
    plot_position_errors(result, out)
    print(f"{out}: {len(result.estimates)} estimators over {result.t_s[-1]:g} s of {result.scenario}")
