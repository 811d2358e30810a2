// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/model_odometry_encoders.h"

#include <cmath>


namespace driftlab {

ModelOdometryEncoders::ModelOdometryEncoders(const DiffDriveGeometry& nominal, const ModelOdometrySettings& settings,
                                             const Pose2& X_map_base_start, RandomStream random)
    : nominal_(nominal), settings_(settings), last_(X_map_base_start), random_(std::move(random)) {}

EncoderReading ModelOdometryEncoders::sample(double t_s, const Pose2& X_map_base_true) {
  // The true motion along the mean heading (the chassis' sideways jitter is
  // not travel), and the true turn.
  const double true_dtheta = wrap_angle(X_map_base_true.theta_rad - last_.theta_rad);
  const double heading = last_.theta_rad + 0.5 * true_dtheta;
  const double true_ds = (X_map_base_true.x_m - last_.x_m) * std::cos(heading) + (X_map_base_true.y_m - last_.y_m) * std::sin(heading);
  last_ = X_map_base_true;
  const OdometryErrorModel& k = settings_.error_model;
  const OdometryCorrection& c = settings_.systematic;
  double ds = true_ds, dtheta = true_dtheta;
  if (ds != 0.0 || dtheta != 0.0) {
    ds += random_.normal(0.0, std::sqrt(k.range_variance_m2(std::abs(true_ds))));
    dtheta += random_.normal(0.0, std::sqrt(k.heading_variance_rad2(std::abs(true_ds), std::abs(true_dtheta))));
  }
  // What odometry reports, so that the correction c recovers the truth.
  const double reported_ds = ds / c.distance_scale;
  const double reported_dtheta = (dtheta - c.drift_rad_per_m * ds) / c.turn_scale;
  const double half_track = 0.5 * nominal_.wheel_separation_m * reported_dtheta;
  const double per_tick = nominal_.metres_per_tick();
  count_[0] += (reported_ds - half_track) / (per_tick * nominal_.left_wheel_scale);
  count_[1] += (reported_ds + half_track) / (per_tick * nominal_.right_wheel_scale);
  return {t_s, static_cast<std::int64_t>(std::floor(count_[0])), static_cast<std::int64_t>(std::floor(count_[1]))};
}

}  // namespace driftlab
