// SPDX-License-Identifier: Apache-2.0
// UMBmark, Borenstein and Feng's bidirectional square test (1996): a robot
// drives an L × L square by its odometry n times clockwise and n times
// counter-clockwise from a known start; the centroids of where it really
// stops reveal its two dominant systematic errors, the wheelbase error Eb
// ("type A": every turn is off by the same α) and the wheel-diameter ratio
// Ed = D_R/D_L ("type B": every straight leg curves, turning it by β).
//
// To first order in α and β (our frame: start at the origin facing +x, y
// left, angles counter-clockwise; a CCW square turns left), a CCW run stops
// at 2L(β − α)·(1, −1) and a CW run at −2L(β + α)·(1, 1). So
//   α = −(x_cw + x_ccw)/(4L) = −(y_cw − y_ccw)/(4L)
//   β = −(x_cw − x_ccw)/(4L) = −(y_cw + y_ccw)/(4L)
// (the paper's Eqs 5-8; x and y are averaged here). These are first-order:
// at Eb = 1.02 and Ed = 1.005 they overstate Eb − 1 by 5%. So they only start
// a Gauss-Newton solution of the exact geometry (each leg an arc of length L
// turning by β, each corner a turn of 90° − α; square_stop below) for the
// centroids, and then
//   Eb = (π/2)/(π/2 − α)                     (a turn of 90° by odometry is 90°/Eb)
//   R = L/β,  Ed = (R + b/2)/(R − b/2)        (the wheels run on arcs of R ± b/2)
// The correction scales each wheel's distance per tick by c_L = 2/(Ed + 1)
// and c_R = 2/(1/Ed + 1) (their mean stays 1) and the wheelbase by Eb.
#pragma once

#include <string>
#include <vector>

namespace driftlab {

struct SquareRunEnd {
  bool clockwise = false;
  double x_m = 0.0;  // where the robot stopped, in the start frame (x forward, y left)
  double y_m = 0.0;
};

struct UmbmarkResult {
  std::size_t clockwise_runs = 0;
  std::size_t counter_clockwise_runs = 0;
  double x_cg_cw_m = 0.0, y_cg_cw_m = 0.0;    // centroids of the stops
  double x_cg_ccw_m = 0.0, y_cg_ccw_m = 0.0;
  double r_cg_cw_m = 0.0, r_cg_ccw_m = 0.0;   // their distances from the start
  double e_max_systematic_m = 0.0;            // the larger: UMBmark's measure of odometric accuracy
  double alpha_rad = 0.0;  // each turn's error (positive: turns fall short)
  double beta_rad = 0.0;   // each leg's curvature (positive: legs curve left)
  double alpha_first_order_rad = 0.0;  // the paper's formulas, before the exact solution
  double beta_first_order_rad = 0.0;
  double e_b = 1.0;        // wheelbase error: true wheelbase over the odometry's
  double e_d = 1.0;        // wheel-diameter ratio: right over left
  // The corrected odometry: per-wheel distance-per-tick scales and wheelbase scale.
  double left_wheel_scale = 1.0;
  double right_wheel_scale = 1.0;
  double wheel_separation_scale = 1.0;

  std::string report() const;  // centroids, α, β, Ed, Eb, E_max and the correction
};

// Where the exact geometry stops a square run: legs of length L that each
// turn by β (arcs), corners of ±(π/2 − α); start at the origin facing +x.
SquareRunEnd square_stop(double alpha_rad, double beta_rad, double side_m, bool clockwise);

// Needs at least one run each way, L > 0 and b > 0; throws std::invalid_argument otherwise.
UmbmarkResult umbmark(const std::vector<SquareRunEnd>& runs, double side_m, double wheelbase_m);

}  // namespace driftlab
