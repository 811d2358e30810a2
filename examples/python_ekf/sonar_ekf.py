# SPDX-License-Identifier: Apache-2.0
"""The sonar EKF of examples/ekf_plugin in Python, over driftlab's pipe protocol.

Eq 4.19 carries the Gaussian pose through each encoder increment (Eq 1.1);
each sonar range is predicted by casting the transducer's axis into the map's
segments, corrected for the cone (the nearest surface inside it is what the
sonar reads), gated, and applied as a scalar EKF update in Joseph form.
Standard library only: 3x3 matrices are lists of rows.
"""
import math
import sys

import driftlab_estimator as dl


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))] for i in range(len(a))]


def transpose(a):
    return [list(row) for row in zip(*a)]


def add(a, b):
    return [[x + y for x, y in zip(ra, rb)] for ra, rb in zip(a, b)]


class SonarEkf(dl.Estimator):
    def __init__(self, hello):
        super().__init__(hello)
        params = hello.params
        model = params.map("error_model")
        self.k_range = model.number("k_range_m2_per_m", None, 0.0)
        self.k_turn = model.number("k_turn_rad2_per_rad", None, 0.0)
        self.k_drift = model.number("k_drift_rad2_per_m", None, 0.0)
        correction = params.map("correction")
        self.distance_scale = correction.number("distance_scale", 1.0, 0.5, 1.5)
        self.turn_scale = correction.number("turn_scale", 1.0, 0.5, 1.5)
        self.drift_per_m = correction.number("drift_rad_per_m", 0.0, -1.0, 1.0)
        self.range_sigma = params.number("range_sigma_m", 0.05, 1e-4, 10.0)
        self.gate = params.number("gate", 3.0, 0.1, 100.0)
        self.max_incidence = params.number("max_incidence_rad", 0.5, 0.0, math.pi / 2)
        if not hello.segments:
            raise dl.ParamError("", "needs a map: give the config a world")
        self.robot = hello.robot
        self.x, self.y, self.theta = hello.start
        self.P = [[0.0] * 3 for _ in range(3)]
        self.previous = None
        self.used = self.gated = self.skipped = 0

    # Eq 1.1, the systematic correction, then Eq 4.19.
    def on_encoder(self, t_s, left_ticks, right_ticks):
        if self.previous is None:
            self.previous = (left_ticks, right_ticks)
            return
        ds, dtheta = self.robot.increment(left_ticks - self.previous[0], right_ticks - self.previous[1])
        self.previous = (left_ticks, right_ticks)
        ds *= self.distance_scale
        dtheta = dtheta * self.turn_scale + self.drift_per_m * ds
        self.propagate(ds, dtheta)

    def on_odometry(self, t_s, delta_s_m, delta_theta_rad, alpha_rad, added=None):
        ds = delta_s_m * self.distance_scale
        self.propagate(ds, delta_theta_rad * self.turn_scale + self.drift_per_m * ds, alpha_rad, added)

    def propagate(self, ds, dtheta, alpha=0.0, added=None):
        heading = self.theta + alpha
        c, s = math.cos(heading), math.sin(heading)
        # F of Eq 4.16, and the move's own noise rotated into the map frame (Eq 4.10-4.11).
        F = [[1.0, 0.0, -ds * s], [0.0, 1.0, ds * c], [0.0, 0.0, 1.0]]
        q_range = self.k_range * abs(ds)
        q_turn = self.k_turn * abs(dtheta) + self.k_drift * abs(ds)
        Q = [[c * c * q_range, c * s * q_range, 0.0], [c * s * q_range, s * s * q_range, 0.0], [0.0, 0.0, q_turn]]
        if added is not None:  # a bridged gap's covariance of (Δs, Δθ), rotated alike (the drift's small share left out)
            a, k = added.s_m2 * self.distance_scale ** 2, added.s_theta_m_rad * self.distance_scale * self.turn_scale
            Q = add(Q, [[c * c * a, c * s * a, c * k], [c * s * a, s * s * a, s * k],
                        [c * k, s * k, added.theta_rad2 * self.turn_scale ** 2]])
        self.P = add(matmul(matmul(F, self.P), transpose(F)), Q)
        self.x += ds * c
        self.y += ds * s
        self.theta = math.remainder(self.theta + dtheta, 2 * math.pi)

    def cast(self, x, y, theta):
        """The cone-corrected range from the sonar at (x, y) facing theta, or None."""
        dx, dy = math.cos(theta), math.sin(theta)
        best = None
        for x0, y0, x1, y1 in self.hello.segments:
            ex, ey = x1 - x0, y1 - y0
            denominator = dx * ey - dy * ex
            if abs(denominator) < 1e-12:
                continue
            t = ((x0 - x) * ey - (y0 - y) * ex) / denominator
            u = ((x0 - x) * dy - (y0 - y) * dx) / denominator
            if t >= 0.0 and 0.0 <= u <= 1.0 and t <= self.robot.sonar_max_range_m and (best is None or t < best[0]):
                best = (t, ex, ey)
        if best is None:
            return None
        t, ex, ey = best
        incidence = math.acos(min(1.0, abs(dx * ey - dy * ex) / math.hypot(ex, ey)))
        if incidence > self.max_incidence:
            return None
        predicted = t * math.cos(incidence) / math.cos(max(0.0, incidence - self.robot.sonar_cone_half_angle_rad))
        return predicted if predicted >= self.robot.sonar_min_range_m else None

    def predict(self, x, y, theta, mount):
        mx, my, mtheta = mount
        c, s = math.cos(theta), math.sin(theta)
        return self.cast(x + c * mx - s * my, y + s * mx + c * my, theta + mtheta)

    def on_sonar(self, t_s, transducer, range_m, max_range):
        if max_range:
            self.skipped += 1
            return
        mount = self.robot.sonars[transducer]
        predicted = self.predict(self.x, self.y, self.theta, mount)
        if predicted is None:
            self.skipped += 1
            return
        H = []
        step = 1e-4
        for i in range(3):
            d = [0.0, 0.0, 0.0]
            d[i] = step
            plus = self.predict(self.x + d[0], self.y + d[1], self.theta + d[2], mount)
            minus = self.predict(self.x - d[0], self.y - d[1], self.theta - d[2], mount)
            if plus is None or minus is None or abs(plus - minus) > 0.1:
                self.skipped += 1
                return
            H.append((plus - minus) / (2 * step))
        P = self.P
        PH = [sum(P[i][k] * H[k] for k in range(3)) for i in range(3)]
        variance = self.range_sigma ** 2
        S = sum(H[i] * PH[i] for i in range(3)) + variance
        innovation = range_m - predicted
        if innovation * innovation > self.gate * self.gate * S:
            self.gated += 1
            return
        K = [PH[i] / S for i in range(3)]
        self.x += K[0] * innovation
        self.y += K[1] * innovation
        self.theta = math.remainder(self.theta + K[2] * innovation, 2 * math.pi)
        # Joseph form: (I - KH) P (I - KH)^T + K R K^T.
        A = [[(1.0 if i == j else 0.0) - K[i] * H[j] for j in range(3)] for i in range(3)]
        P = add(matmul(matmul(A, P), transpose(A)), [[K[i] * variance * K[j] for j in range(3)] for i in range(3)])
        self.P = [[0.5 * (P[i][j] + P[j][i]) for j in range(3)] for i in range(3)]
        self.used += 1

    def estimate(self):
        return (self.x, self.y, self.theta), self.P


if __name__ == "__main__":
    code = dl.serve(SonarEkf)
    print("sonar_ekf.py: done", file=sys.stderr)
    sys.exit(code)
