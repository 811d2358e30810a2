// SPDX-License-Identifier: Apache-2.0
#include "estimators/error_model_fit.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "estimators/pose2.h"
#include "estimators/statistics.h"

namespace driftlab {

namespace {

constexpr double kZ95 = 1.959963984540054;
// Windows whose motion is below these carry no heading variance to speak of.
constexpr double kStillTravel_m = 1e-3;
constexpr double kStillTurn_rad = 1e-3;
constexpr double kSmallestVariance = 1e-18;

FittedParameter wald(double value, double variance) {
  const double se = std::sqrt(std::max(variance, 0.0));
  return {value, value - kZ95 * se, value + kZ95 * se};
}

}  // namespace

OdometryErrorModel ErrorModelFit::model() const {
  OdometryErrorModel m;
  m.k_range_m2_per_m = k_range_m2_per_m.value;
  m.k_turn_rad2_per_rad = k_turn_rad2_per_rad.value;
  m.k_drift_rad2_per_m = k_drift_rad2_per_m.value;
  return m;
}

OdometryCorrection ErrorModelFit::correction() const {
  OdometryCorrection c;
  c.distance_scale = distance_scale.value;
  c.turn_scale = turn_scale.value;
  c.drift_rad_per_m = drift_rad_per_m.value;
  return c;
}

ErrorModelFit fit_error_model(const std::vector<MotionWindow>& windows, const ErrorModelFitOptions& options) {
  std::vector<const MotionWindow*> range, heading;
  for (const MotionWindow& w : windows) {
    if (w.travelled_m >= options.min_travel_m && w.turned_rad <= options.max_turn_for_range_rad) range.push_back(&w);
    if (w.travelled_m >= kStillTravel_m || w.turned_rad >= kStillTurn_rad) heading.push_back(&w);
  }
  if (range.size() < 3 || heading.size() < 3) {
    throw std::invalid_argument("fit_error_model needs at least 3 straight windows that travel and 3 that move; got " +
                                std::to_string(range.size()) + " and " + std::to_string(heading.size()));
  }
  ErrorModelFit fit;
  fit.systematic = options.systematic;
  fit.range_windows = range.size();
  fit.heading_windows = heading.size();

  // Distance: weights 1/s make c_s a closed form, and kR then too.
  double c_s = 1.0;
  if (options.systematic) {
    double num = 0.0, den = 0.0;
    for (const MotionWindow* w : range) {
      num += w->true_distance_m * w->odometry_distance_m / w->travelled_m;
      den += w->odometry_distance_m * w->odometry_distance_m / w->travelled_m;
    }
    c_s = num / den;
  }
  double sum = 0.0;
  for (const MotionWindow* w : range) {
    const double e = w->true_distance_m - c_s * w->odometry_distance_m;
    sum += e * e / w->travelled_m;
  }
  const double dof = static_cast<double>(range.size()) - (options.systematic ? 1.0 : 0.0);
  const double k_range = sum / dof;
  fit.k_range_m2_per_m = {k_range, sum / chi_square_quantile(0.975, dof), sum / chi_square_quantile(0.025, dof)};
  if (options.systematic) {
    double den = 0.0;
    for (const MotionWindow* w : range) den += w->odometry_distance_m * w->odometry_distance_m / (k_range * w->travelled_m);
    fit.distance_scale = wald(c_s, 1.0 / den);
  } else {
    fit.distance_scale = {1.0, 1.0, 1.0};
  }

  // Heading: alternate the mean (weighted least squares for c_θ, δ) and the
  // variances (iteratively reweighted least squares on e², whose fixed point
  // is the maximum-likelihood kθ, kD), until both settle.
  const std::size_t n = heading.size();
  Eigen::VectorXd a(n), s(n), e2(n);
  for (std::size_t j = 0; j < n; ++j) {
    a[static_cast<Eigen::Index>(j)] = heading[j]->turned_rad;
    s[static_cast<Eigen::Index>(j)] = heading[j]->travelled_m;
  }
  double c_theta = 1.0, drift = 0.0, k_turn = 0.0, k_drift = 0.0;
  const auto residual = [&](const MotionWindow* w) {
    return wrap_angle(w->true_turn_rad - (c_theta * w->odometry_turn_rad + drift * w->signed_travel_m));
  };
  Eigen::Matrix2d mean_information = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d variance_information = Eigen::Matrix2d::Zero();
  for (int iteration = 1; iteration <= 200; ++iteration) {
    fit.iterations = iteration;
    for (std::size_t j = 0; j < n; ++j) {
      const double e = residual(heading[j]);
      e2[static_cast<Eigen::Index>(j)] = e * e;
    }
    // Variances: start from equal weights, then 1/σ⁴.
    double new_turn = k_turn, new_drift = k_drift;
    for (int inner = 0; inner < 50; ++inner) {
      Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
      Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
      for (std::size_t j = 0; j < n; ++j) {
        const auto i = static_cast<Eigen::Index>(j);
        const double variance = std::max(new_turn * a[i] + new_drift * s[i], kSmallestVariance);
        const double weight = (iteration == 1 && inner == 0) ? 1.0 : 1.0 / (variance * variance);
        const Eigen::Vector2d x(a[i], s[i]);
        normal += weight * x * x.transpose();
        rhs += weight * x * e2[i];
      }
      Eigen::Vector2d k = normal.ldlt().solve(rhs);
      // Variances cannot be negative: fit the other one alone.
      if (k[0] < 0.0) k = Eigen::Vector2d(0.0, std::max(rhs[1] / normal(1, 1), 0.0));
      if (k[1] < 0.0) k = Eigen::Vector2d(std::max(rhs[0] / normal(0, 0), 0.0), 0.0);
      const bool settled = std::abs(k[0] - new_turn) <= 1e-10 * std::abs(k[0]) && std::abs(k[1] - new_drift) <= 1e-10 * std::abs(k[1]);
      new_turn = k[0];
      new_drift = k[1];
      variance_information = 0.5 * normal;  // Fisher information of (kθ, kD) at these weights
      if (settled) break;
    }
    const bool variances_settled = std::abs(new_turn - k_turn) <= 1e-9 * new_turn && std::abs(new_drift - k_drift) <= 1e-9 * new_drift;
    k_turn = new_turn;
    k_drift = new_drift;
    if (!options.systematic) {
      if (variances_settled) break;
      continue;
    }
    // Mean: (c_θ, δ) by weighted least squares, weights 1/σ².
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      const double variance = std::max(k_turn * a[i] + k_drift * s[i], kSmallestVariance);
      const Eigen::Vector2d x(heading[j]->odometry_turn_rad, heading[j]->signed_travel_m);
      // The truth's turn, unwrapped to lie near the odometry's.
      const double target = heading[j]->odometry_turn_rad + wrap_angle(heading[j]->true_turn_rad - heading[j]->odometry_turn_rad);
      normal += x * x.transpose() / variance;
      rhs += x * target / variance;
    }
    const Eigen::Vector2d mean = normal.ldlt().solve(rhs);
    const bool mean_settled = std::abs(mean[0] - c_theta) <= 1e-12 && std::abs(mean[1] - drift) <= 1e-12;
    c_theta = mean[0];
    drift = mean[1];
    mean_information = normal;
    if (variances_settled && mean_settled) break;
  }
  const Eigen::Matrix2d variance_covariance = variance_information.inverse();
  fit.k_turn_rad2_per_rad = wald(k_turn, variance_covariance(0, 0));
  fit.k_drift_rad2_per_m = wald(k_drift, variance_covariance(1, 1));
  if (options.systematic) {
    const Eigen::Matrix2d mean_covariance = mean_information.inverse();
    fit.turn_scale = wald(c_theta, mean_covariance(0, 0));
    fit.drift_rad_per_m = wald(drift, mean_covariance(1, 1));
  } else {
    fit.turn_scale = {1.0, 1.0, 1.0};
    fit.drift_rad_per_m = {0.0, 0.0, 0.0};
  }
  return fit;
}

}  // namespace driftlab
