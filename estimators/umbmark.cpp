// SPDX-License-Identifier: Apache-2.0
#include "estimators/umbmark.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace driftlab {

SquareRunEnd square_stop(double alpha_rad, double beta_rad, double side_m, bool clockwise) {
  SquareRunEnd stop;
  stop.clockwise = clockwise;
  double theta = 0.0;
  for (int leg = 0; leg < 4; ++leg) {
    if (std::abs(beta_rad) > 1e-12) {
      const double radius = side_m / beta_rad;
      stop.x_m += radius * (std::sin(theta + beta_rad) - std::sin(theta));
      stop.y_m -= radius * (std::cos(theta + beta_rad) - std::cos(theta));
    } else {
      stop.x_m += side_m * std::cos(theta);
      stop.y_m += side_m * std::sin(theta);
    }
    theta += beta_rad + (clockwise ? -1.0 : 1.0) * (M_PI / 2.0 - alpha_rad);
  }
  return stop;
}

namespace {

// Gauss-Newton on the four centroid coordinates, from the first-order (α, β).
void solve_exact(double side_m, const double centroid[4], double* alpha, double* beta) {
  const auto residual = [&](double a, double b, double r[4]) {
    const SquareRunEnd cw = square_stop(a, b, side_m, true), ccw = square_stop(a, b, side_m, false);
    r[0] = cw.x_m - centroid[0];
    r[1] = cw.y_m - centroid[1];
    r[2] = ccw.x_m - centroid[2];
    r[3] = ccw.y_m - centroid[3];
  };
  for (int iteration = 0; iteration < 50; ++iteration) {
    double r[4], ra[4], rb[4];
    const double h = 1e-7;
    residual(*alpha, *beta, r);
    residual(*alpha + h, *beta, ra);
    residual(*alpha, *beta + h, rb);
    double jtj[3] = {0.0, 0.0, 0.0}, jtr[2] = {0.0, 0.0};
    for (int i = 0; i < 4; ++i) {
      const double ja = (ra[i] - r[i]) / h, jb = (rb[i] - r[i]) / h;
      jtj[0] += ja * ja;
      jtj[1] += ja * jb;
      jtj[2] += jb * jb;
      jtr[0] += ja * r[i];
      jtr[1] += jb * r[i];
    }
    const double det = jtj[0] * jtj[2] - jtj[1] * jtj[1];
    if (!(std::abs(det) > 0.0)) return;
    const double da = -(jtj[2] * jtr[0] - jtj[1] * jtr[1]) / det;
    const double db = -(jtj[0] * jtr[1] - jtj[1] * jtr[0]) / det;
    *alpha += da;
    *beta += db;
    if (std::abs(da) < 1e-13 && std::abs(db) < 1e-13) return;
  }
}

}  // namespace

UmbmarkResult umbmark(const std::vector<SquareRunEnd>& runs, double side_m, double wheelbase_m) {
  if (!(side_m > 0.0 && side_m <= 1000.0) || !(wheelbase_m > 0.0 && wheelbase_m <= 100.0)) {
    throw std::invalid_argument("umbmark needs a side in (0, 1000] m and a wheelbase in (0, 100] m");
  }
  UmbmarkResult r;
  for (const SquareRunEnd& run : runs) {
    if (!std::isfinite(run.x_m) || !std::isfinite(run.y_m)) throw std::invalid_argument("umbmark: a stop is not finite");
    // The odometry drove 4L: its stop can be no farther than that from the start.
    if (std::hypot(run.x_m, run.y_m) > 4.0 * side_m) {
      throw std::invalid_argument("umbmark: a stop lies " + std::to_string(std::hypot(run.x_m, run.y_m)) +
                                  " m from the start, farther than the square's path (4 x " + std::to_string(side_m) + " m)");
    }
    if (run.clockwise) {
      ++r.clockwise_runs;
      r.x_cg_cw_m += run.x_m;
      r.y_cg_cw_m += run.y_m;
    } else {
      ++r.counter_clockwise_runs;
      r.x_cg_ccw_m += run.x_m;
      r.y_cg_ccw_m += run.y_m;
    }
  }
  if (r.clockwise_runs == 0 || r.counter_clockwise_runs == 0) {
    throw std::invalid_argument("umbmark needs runs both clockwise and counter-clockwise");
  }
  r.x_cg_cw_m /= static_cast<double>(r.clockwise_runs);
  r.y_cg_cw_m /= static_cast<double>(r.clockwise_runs);
  r.x_cg_ccw_m /= static_cast<double>(r.counter_clockwise_runs);
  r.y_cg_ccw_m /= static_cast<double>(r.counter_clockwise_runs);
  r.r_cg_cw_m = std::hypot(r.x_cg_cw_m, r.y_cg_cw_m);
  r.r_cg_ccw_m = std::hypot(r.x_cg_ccw_m, r.y_cg_ccw_m);
  r.e_max_systematic_m = std::max(r.r_cg_cw_m, r.r_cg_ccw_m);
  const double four_l = 4.0 * side_m;
  const double alpha_x = -(r.x_cg_cw_m + r.x_cg_ccw_m) / four_l, alpha_y = -(r.y_cg_cw_m - r.y_cg_ccw_m) / four_l;
  const double beta_x = -(r.x_cg_cw_m - r.x_cg_ccw_m) / four_l, beta_y = -(r.y_cg_cw_m + r.y_cg_ccw_m) / four_l;
  r.alpha_first_order_rad = 0.5 * (alpha_x + alpha_y);
  r.beta_first_order_rad = 0.5 * (beta_x + beta_y);
  r.alpha_rad = r.alpha_first_order_rad;
  r.beta_rad = r.beta_first_order_rad;
  const double centroid[4] = {r.x_cg_cw_m, r.y_cg_cw_m, r.x_cg_ccw_m, r.y_cg_ccw_m};
  solve_exact(side_m, centroid, &r.alpha_rad, &r.beta_rad);
  r.e_b = (M_PI / 2.0) / (M_PI / 2.0 - r.alpha_rad);
  if (r.beta_rad != 0.0) {
    const double radius = side_m / r.beta_rad;
    r.e_d = (radius + wheelbase_m / 2.0) / (radius - wheelbase_m / 2.0);
  }
  r.left_wheel_scale = 2.0 / (r.e_d + 1.0);
  r.right_wheel_scale = 2.0 / (1.0 / r.e_d + 1.0);
  r.wheel_separation_scale = r.e_b;
  // Stops this far off (a turn short by 90°, a leg curving on a circle the
  // wheelbase's size, a wheelbase or a wheel off by a factor of 2) are no
  // small error, which UMBmark's geometry assumes: no calibration, said so.
  // Eb and Ed in range (NaN is not) make α, β and both wheel scales finite.
  if (!(r.e_b >= 0.5 && r.e_b <= 2.0 && r.e_d >= 0.5 && r.e_d <= 2.0)) {
    throw std::invalid_argument("umbmark: these stops give no calibration (alpha " + std::to_string(r.alpha_rad) + " rad, beta " +
                                std::to_string(r.beta_rad) +
                                " rad): errors this large lie outside UMBmark's model of small wheel and wheelbase errors");
  }
  return r;
}

std::string UmbmarkResult::report() const {
  char text[1200];
  std::snprintf(text, sizeof text,
                "centroid of the stops: clockwise (%+.4f, %+.4f) m over %zu runs, counter-clockwise (%+.4f, %+.4f) m over %zu runs\n"
                "E_max,syst = %.4f m (the farther centroid from the start)\n"
                "alpha = %+.5f rad (%+.3f deg: each 90 deg turn falls short by it), beta = %+.5f rad (%+.3f deg: each leg curves left by it)\n"
                "  (the paper's first-order formulas: alpha %+.5f rad, beta %+.5f rad)\n"
                "Eb = %.5f (wheelbase over the odometry's), Ed = %.5f (right wheel diameter over left)\n"
                "odometry_calibration: {left_wheel_scale: %.7f, right_wheel_scale: %.7f, wheel_separation_scale: %.6f}\n",
                x_cg_cw_m, y_cg_cw_m, clockwise_runs, x_cg_ccw_m, y_cg_ccw_m, counter_clockwise_runs, e_max_systematic_m,
                alpha_rad, alpha_rad * 180.0 / M_PI, beta_rad, beta_rad * 180.0 / M_PI, alpha_first_order_rad,
                beta_first_order_rad, e_b, e_d, left_wheel_scale,
                right_wheel_scale, wheel_separation_scale);
  return text;
}

}  // namespace driftlab
