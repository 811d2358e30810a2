// SPDX-License-Identifier: Apache-2.0
// An extended Kalman filter on the Gaussian pose: Eq 4.19 carries the mean
// and covariance through every odometry increment, and each sonar range
// corrects them against the map. A reading is predicted by casting the
// transducer's axis into the map (MapRayCaster); the sonar reads the nearest
// surface inside its cone, so a flat surface met at incidence φ on the axis
// reads d⊥ / cos(max(0, φ − cone half-angle)) rather than the axis's d⊥ / cos φ.
// The range's Jacobian in (x, y, θ) is taken by central differences; an
// innovation beyond `gate` standard deviations is rejected, the rest are
// scalar EKF updates in Joseph form (which keeps the covariance symmetric and
// positive semi-definite).
//
//   estimators:
//     ekf:
//       type: plugin
//       library: build/libsonar_ekf.so
//       estimator: sonar_ekf
//       params:
//         error_model: {k_range_m2_per_m: ..., k_turn_rad2_per_rad: ..., k_drift_rad2_per_m: ...}
//         correction: {distance_scale: 1.0, turn_scale: 1.0, drift_rad_per_m: 0.0}
//         range_sigma_m: 0.05       # the range noise the filter assumes, m
//         gate: 3.0                 # innovations beyond this many σ are rejected
//         max_incidence_rad: 0.5    # steeper hits reflect away: not used
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "estimators/estimator_plugin.h"
#include "estimators/gaussian_pose.h"
#include "estimators/map_ray_caster.h"
#include "estimators/odometry_driven_estimator.h"

namespace {

using driftlab::ParamReader;
using driftlab::Pose2;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct SonarEkfSettings {
  driftlab::OdometryErrorModel error_model;
  driftlab::OdometryCorrection correction;
  double range_sigma_m = 0.05;
  double gate = 3.0;
  double max_incidence_rad = 0.5;
};

SonarEkfSettings read_settings(ParamReader& params) {
  SonarEkfSettings s;
  ParamReader& model = params.map("error_model");
  s.error_model.k_range_m2_per_m = model.required_number("k_range_m2_per_m", 0.0, kInfinity);
  s.error_model.k_turn_rad2_per_rad = model.required_number("k_turn_rad2_per_rad", 0.0, kInfinity);
  s.error_model.k_drift_rad2_per_m = model.required_number("k_drift_rad2_per_m", 0.0, kInfinity);
  ParamReader& correction = params.map("correction");
  s.correction.distance_scale = correction.number("distance_scale", 1.0, 0.5, 1.5);
  s.correction.turn_scale = correction.number("turn_scale", 1.0, 0.5, 1.5);
  s.correction.drift_rad_per_m = correction.number("drift_rad_per_m", 0.0, -1.0, 1.0);
  s.range_sigma_m = params.number("range_sigma_m", s.range_sigma_m, 1e-4, 10.0);
  s.gate = params.number("gate", s.gate, 0.1, 100.0);
  s.max_incidence_rad = params.number("max_incidence_rad", s.max_incidence_rad, 0.0, M_PI / 2.0);
  return s;
}

class SonarEkf final : public driftlab::OdometryDrivenEstimator {
 public:
  SonarEkf(const driftlab::EstimatorContext& context, const SonarEkfSettings& settings)
      : OdometryDrivenEstimator(context.name, context.geometry, settings.correction),
        settings_(settings),
        sonars_(context.sonars),
        pose_{context.X_map_base_start, Eigen::Matrix3d::Zero()} {
    if (!context.map) throw std::invalid_argument("needs a map: give the config a world");
    caster_.emplace(*context.map);
  }

  Pose2 pose_map_base() const override { return pose_.mean; }
  std::optional<Eigen::Matrix3d> covariance_map() const override { return pose_.covariance; }

  void on_sonar(const driftlab::SonarReading& reading) override {
    if (reading.max_range || reading.transducer < 0 ||
        reading.transducer >= static_cast<int>(sonars_.X_base_sonar.size())) {
      ++skipped_;
      return;
    }
    const Pose2& mount = sonars_.X_base_sonar[static_cast<std::size_t>(reading.transducer)];
    double predicted = 0.0;
    if (!predict(pose_.mean, mount, &predicted)) {
      ++skipped_;
      return;
    }
    // ∂range/∂(x, y, θ) by central differences; a step that meets another
    // surface (or none) makes the reading unusable here.
    Eigen::RowVector3d H;
    const double steps[3] = {1e-4, 1e-4, 1e-4};
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d delta = Eigen::Vector3d::Zero();
      delta(i) = steps[i];
      double plus = 0.0, minus = 0.0;
      if (!predict(moved(pose_.mean, delta), mount, &plus) || !predict(moved(pose_.mean, -delta), mount, &minus) ||
          std::abs(plus - minus) > 0.1) {
        ++skipped_;
        return;
      }
      H(i) = (plus - minus) / (2.0 * steps[i]);
    }
    const double variance = settings_.range_sigma_m * settings_.range_sigma_m;
    const double innovation = reading.range_m - predicted;
    const double S = (H * pose_.covariance * H.transpose())(0, 0) + variance;
    if (innovation * innovation > settings_.gate * settings_.gate * S) {
      ++gated_;
      return;
    }
    const Eigen::Vector3d K = pose_.covariance * H.transpose() / S;
    const Eigen::Vector3d correction = K * innovation;
    pose_.mean = moved(pose_.mean, correction);
    const Eigen::Matrix3d I_KH = Eigen::Matrix3d::Identity() - K * H;
    pose_.covariance = I_KH * pose_.covariance * I_KH.transpose() + K * variance * K.transpose();
    pose_.covariance = 0.5 * (pose_.covariance + pose_.covariance.transpose());
    ++used_;
  }

  std::string diagnostics() const override {
    char text[160];
    std::snprintf(text, sizeof text, "sonar readings: %llu used, %llu gated out, %llu not predictable\n",
                  static_cast<unsigned long long>(used_), static_cast<unsigned long long>(gated_),
                  static_cast<unsigned long long>(skipped_));
    return text;
  }

 private:
  void on_increment(const driftlab::OdometryIncrement& corrected) override {
    pose_ = driftlab::propagate(pose_, corrected, settings_.error_model);
  }

  static Pose2 moved(const Pose2& pose, const Eigen::Vector3d& delta) {
    return {pose.x_m + delta(0), pose.y_m + delta(1), std::remainder(pose.theta_rad + delta(2), 2.0 * M_PI)};
  }

  // The range the transducer at `mount` should read from the base pose X_map_base.
  bool predict(const Pose2& X_map_base, const Pose2& mount, double* range_m) const {
    const double c = std::cos(X_map_base.theta_rad), s = std::sin(X_map_base.theta_rad);
    const Eigen::Vector2d origin(X_map_base.x_m + c * mount.x_m - s * mount.y_m,
                                 X_map_base.y_m + s * mount.x_m + c * mount.y_m);
    const driftlab::RayHit hit = caster_->cast(origin, X_map_base.theta_rad + mount.theta_rad, sonars_.max_range_m);
    if (!hit.hit || hit.incidence_rad > settings_.max_incidence_rad) return false;
    const double perpendicular_m = hit.distance_m * std::cos(hit.incidence_rad);
    *range_m = perpendicular_m / std::cos(std::max(0.0, hit.incidence_rad - sonars_.cone_half_angle_rad));
    return *range_m >= sonars_.min_range_m;
  }

  SonarEkfSettings settings_;
  driftlab::SonarRing2D sonars_;
  std::optional<driftlab::MapRayCaster> caster_;
  driftlab::GaussianPose pose_;
  unsigned long long used_ = 0, gated_ = 0, skipped_ = 0;
};

void register_types(driftlab::EstimatorRegistry& registry) {
  registry.add("sonar_ekf", [](const driftlab::EstimatorContext& context, ParamReader& params) {
    return std::unique_ptr<driftlab::PoseEstimator>(std::make_unique<SonarEkf>(context, read_settings(params)));
  });
}

}  // namespace

DRIFTLAB_ESTIMATOR_PLUGIN(register_types)
