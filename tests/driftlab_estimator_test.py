# SPDX-License-Identifier: Apache-2.0
"""The pipe protocol's Python client module (tools/driftlab_estimator.py) on its own."""
import contextlib
import io
import json
import math
import unittest

import driftlab_estimator as dl

HELLO = {
    "type": "hello", "seq": 1, "protocol": 1, "estimator": "py", "seed": 5,
    "params": {"gate": 2.0, "inner": {"n": 3}},
    "robot": {"wheel_radius_m": 0.1, "wheel_separation_m": 0.5, "ticks_per_wheel_rev": 1000.0,
              "left_wheel_scale": 1.0, "right_wheel_scale": 1.0, "sonars": [{"x_m": 0.1, "y_m": 0.0, "theta_rad": 0.0}],
              "sonar_fires": True, "sonar_max_range_m": 5.0, "sonar_min_range_m": 0.15,
              "sonar_cone_half_angle_rad": 0.26},
    "map": {"segments": [[0, 0, 1, 0]]},
    "start": {"x_m": 1.0, "y_m": 2.0, "theta_rad": 0.5},
}


class Counting(dl.Estimator):
    def __init__(self, hello):
        super().__init__(hello)
        self.gate = hello.params.number("gate", 3.0, 0.0, 10.0)
        self.n = hello.params.map("inner").integer("n", 1, 1, 5)
        self.ticks = 0

    def on_encoder(self, t_s, left_ticks, right_ticks):
        self.ticks += left_ticks + right_ticks

    def estimate(self):
        return (float(self.ticks), self.gate, self.n), [[1, 0, 0], [0, 1, 0], [0, 0, 1]]


def transcript(factory, messages):
    out = io.StringIO()
    code = dl.serve(factory, io.BytesIO("".join(json.dumps(m) + "\n" for m in messages).encode()), out)
    return code, [json.loads(line) for line in out.getvalue().splitlines()]


class ServeTest(unittest.TestCase):
    def test_answers_each_request_with_its_seq(self):
        code, answers = transcript(Counting, [
            HELLO,
            {"type": "encoder", "seq": 2, "t_s": 0.0, "left_ticks": 1, "right_ticks": 2},
            {"type": "estimate", "seq": 3, "t_s": 0.0},
            {"type": "end", "seq": 4}])
        self.assertEqual(code, 0)
        self.assertEqual(answers, [
            {"type": "ready", "protocol": 1},
            {"type": "estimate", "seq": 3, "pose": [3.0, 2.0, 3.0], "covariance": [1, 0, 0, 0, 1, 0, 0, 0, 1]}])

    def test_the_default_estimator_stays_at_the_start(self):
        _, answers = transcript(dl.Estimator, [dict(HELLO, params={}), {"type": "estimate", "seq": 2, "t_s": 0.0}, {"type": "end", "seq": 3}])
        self.assertEqual(answers[1], {"type": "estimate", "seq": 2, "pose": [1.0, 2.0, 0.5]})

    def test_a_refused_parameter_names_its_key(self):
        bad = dict(HELLO, params={"gate": 20.0})
        _, answers = transcript(Counting, [bad])
        self.assertEqual(answers, [{"type": "error", "param": "gate", "message": "must lie in [0, 10], got 20"}])

    def test_an_unknown_parameter_is_refused(self):
        bad = dict(HELLO, params={"gate": 1.0, "inner": {"n": 2, "m": 1}})
        _, answers = transcript(Counting, [bad])
        self.assertEqual(answers, [{"type": "error", "param": "inner.m", "message": "is not a known parameter"}])

    def test_another_protocol_version_is_refused(self):
        _, answers = transcript(Counting, [dict(HELLO, protocol=2)])
        self.assertEqual(answers[0]["type"], "error")


class RobotTest(unittest.TestCase):
    def test_increment_is_eq_1_1(self):
        robot = dl.Hello(HELLO).robot
        per_tick = 2.0 * math.pi * 0.1 / 1000.0
        delta_s, delta_theta = robot.increment(100, 300)
        self.assertAlmostEqual(delta_s, 200 * per_tick, places=15)
        self.assertAlmostEqual(delta_theta, 200 * per_tick / 0.5, places=15)

    def test_an_encoder_only_estimator_follows_increments_by_default(self):
        # Dead reckoning from counts alone, fed a replayed log's increments
        # instead: the default on_odometry turns them into the counts that give
        # them back (to a tick), so it drives, where it stood still before.
        class Counts(dl.Estimator):
            def __init__(self, hello):
                super().__init__(hello)
                self.pose, self.last = list(hello.start), None

            def on_encoder(self, t_s, left_ticks, right_ticks):
                if self.last is not None:
                    ds, dtheta = self.hello.robot.increment(left_ticks - self.last[0], right_ticks - self.last[1])
                    self.pose[0] += ds * math.cos(self.pose[2])
                    self.pose[1] += ds * math.sin(self.pose[2])
                    self.pose[2] += dtheta
                self.last = (left_ticks, right_ticks)

        hello = dl.Hello(HELLO)
        estimator = Counts(hello)
        truth = list(hello.start)
        estimator.on_odometry(0.0, 0.0, 0.0, 0.0)
        for k in range(1, 2001):  # 20 m of 1 cm steps, turning 0.3 rad a metre
            estimator.on_odometry(0.01 * k, 0.01, 0.003, 0.0)
            truth[0] += 0.01 * math.cos(truth[2])
            truth[1] += 0.01 * math.sin(truth[2])
            truth[2] += 0.003
        per_tick = 2.0 * math.pi * 0.1 / 1000.0
        # Each wheel's count is within half a tick of its distance at every step.
        self.assertLess(math.hypot(estimator.pose[0] - truth[0], estimator.pose[1] - truth[1]), 0.02)
        self.assertLess(abs(estimator.pose[2] - truth[2]), per_tick / 0.5)
        # One that reads neither counts nor increments is left alone.
        still = dl.Estimator(hello)
        still.on_odometry(1.0, 5.0, 1.0, 0.0)
        self.assertEqual(still.estimate(), hello.start)

    def test_a_bridged_gaps_variance_reaches_an_on_odometry_that_takes_it_and_is_said_once_to_one_that_does_not(self):
        bridged = {"type": "odometry", "seq": 2, "t_s": 0.5, "delta_s_m": 0.1, "delta_theta_rad": 0.02, "alpha_rad": 0.0,
                   "added": {"s_m2": 4e-4, "theta_rad2": 9e-4, "s_theta_m_rad": -3e-4}}
        plain = {"type": "odometry", "seq": 3, "t_s": 0.6, "delta_s_m": 0.01, "delta_theta_rad": 0.0, "alpha_rad": 0.0}
        calls = []

        class Takes(dl.Estimator):
            def on_odometry(self, t_s, delta_s_m, delta_theta_rad, alpha_rad, added=None):
                calls.append((t_s, added))

        class Ignores(dl.Estimator):
            def on_odometry(self, t_s, delta_s_m, delta_theta_rad, alpha_rad):
                calls.append((t_s, "four numbers"))

        messages = [dict(HELLO, params={}), bridged, plain, dict(bridged, seq=4, t_s=0.9), {"type": "end", "seq": 5}]
        self.assertEqual(transcript(Takes, messages)[0], 0)
        self.assertEqual(calls, [(0.5, dl.IncrementVariance(4e-4, 9e-4, -3e-4)), (0.6, None),
                                 (0.9, dl.IncrementVariance(4e-4, 9e-4, -3e-4))])
        self.assertEqual(calls[0][1].s_theta_m_rad, -3e-4)
        calls.clear()
        stderr = io.StringIO()
        with contextlib.redirect_stderr(stderr):
            self.assertEqual(transcript(Ignores, messages)[0], 0)
        self.assertEqual(calls, [(0.5, "four numbers"), (0.6, "four numbers"), (0.9, "four numbers")])
        said = stderr.getvalue().splitlines()
        self.assertEqual(said, ["driftlab_estimator: Ignores.on_odometry takes no `added`: a bridged gap's variance "
                                "(from t = 0.5 s on) is not passed to it"])

    def test_numpy_poses_and_covariances_are_answered(self):
        class ArrayLike:  # what a NumPy array offers: rows that are arrays, and tolist()
            def __init__(self, rows):
                self.rows = rows

            def tolist(self):
                return [r.tolist() if hasattr(r, "tolist") else r for r in self.rows]

            def __iter__(self):
                return iter(self.rows)

            def __len__(self):
                return len(self.rows)

        covariance = ArrayLike([ArrayLike([1.0, 0.0, 0.0]), ArrayLike([0.0, 2.0, 0.0]), ArrayLike([0.0, 0.0, 3.0])])
        answer = dl._answer(4, (ArrayLike([1.0, 2.0, 0.5]), covariance))
        self.assertEqual(answer, {"type": "estimate", "seq": 4, "pose": [1.0, 2.0, 0.5],
                                  "covariance": [1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0]})
        try:
            import numpy
        except ImportError:
            return  # the NumPy case itself runs where NumPy is (python3-numpy, which the test set-up installs)
        answer = dl._answer(5, (numpy.array([1.0, 2.0, 0.5]), numpy.diag([1.0, 2.0, 3.0])))
        self.assertEqual(answer["covariance"], [1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0])
        self.assertEqual(dl._answer(6, numpy.array([1.0, 2.0, 0.5]))["pose"], [1.0, 2.0, 0.5])
        self.assertEqual(dl._answer(7, (numpy.float64(1.0), 2, 3))["pose"], [1.0, 2.0, 3.0])


if __name__ == "__main__":
    unittest.main()
