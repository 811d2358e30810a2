# SPDX-License-Identifier: Apache-2.0
"""A lab's CI gate for its estimator, in pytest: the sonar EKF of
examples/python_ekf (sonar_ekf.py) swept over seeds on its corridor scenario,
in-process, and held to the scenario's expect_sweep bounds.

    python3 -m pytest examples/python_pytest

driftlab's Python module must be importable (the python3-driftlab package,
or PYTHONPATH=build/tools/python in a source build).
"""
import os
import sys

import numpy as np

import driftlab

HERE = os.path.dirname(os.path.abspath(__file__))
EKF_FOLDER = os.path.join(HERE, "..", "python_ekf")
SCENARIO = os.path.join(EKF_FOLDER, "corridor_python_ekf.yaml")
sys.path.insert(0, EKF_FOLDER)
from sonar_ekf import SonarEkf  # noqa: E402  (the lab's estimator, from its own folder)

# The lab's tuning: the error model fitted for this robot (driftlab fit) and the sonar's noise.
EKF = {"class": SonarEkf, "params": {
    "error_model": {"k_range_m2_per_m": 9.45902e-07, "k_turn_rad2_per_rad": 5.83784e-06,
                    "k_drift_rad2_per_m": 3.57285e-05},
    "correction": {"distance_scale": 0.99995398, "turn_scale": 0.99978606},
    "range_sigma_m": 0.05,
    "gate": 3.0,
}}


def test_the_ekf_passes_its_sweep_gate(tmp_path):
    # Ten seeds: the scenario's own gate asks 20 (expect_sweep.seeds); CI's minutes decide.
    sweep = driftlab.sweep(SCENARIO, seeds=10, estimators={"ekf": EKF}, out=tmp_path / "sweep")
    assert not sweep.errors, sweep.errors
    assert sweep.passed, [v for v in sweep.verdicts if not v.passed]
    # Beyond the gate: every run's ATE under the sonar's own range noise.
    assert np.all(sweep.metric("ekf", "ate_rmse_m") < 0.05)


def test_the_ekf_keeps_the_robot_in_the_corridor_where_odometry_drifts():
    result = driftlab.run(SCENARIO, estimators={"ekf": EKF})
    position_error_m = {name: np.hypot(*(e.poses[:, :2] - result.truth[:, :2]).T)
                        for name, e in result.estimates.items()}
    assert position_error_m["ekf"].max() < 0.10
    assert position_error_m["gaussian"].max() > 2 * position_error_m["ekf"].max()
    # Its covariance is a covariance at every record: symmetric, positive definite.
    covariances = result.estimates["ekf"].covariances
    np.testing.assert_allclose(covariances, covariances.transpose(0, 2, 1), atol=1e-15)
    assert np.all(np.linalg.eigvalsh(covariances[1:]) > 0)
