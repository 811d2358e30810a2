#include "estimators/sampled_pose.h"

#include <cmath>
#include <utility>

#include "estimators/dead_reckoning.h"

namespace driftlab {

void sample_motion(SampleSet& samples, const SampledMotion& motion, const OdometryErrorModel& model,
                   RandomStream& random) {
  const double ds_sd = std::sqrt(model.range_variance_m2(motion.travelled_m));
  const double dtheta_sd = std::sqrt(model.heading_variance_rad2(motion.travelled_m, motion.turned_rad));
  const OdometryIncrement& mean = motion.increment;
  for (Pose2& pose : samples.mutable_poses()) {
    const double ds = random.normal(mean.delta_s_m, ds_sd);              // Eq 3-4
    const double dtheta = random.normal(mean.delta_theta_rad, dtheta_sd);
    const double direction = pose.theta_rad + mean.alpha_rad;            // Eq 3-7
    pose.x_m += ds * std::cos(direction);
    pose.y_m += ds * std::sin(direction);
    pose.theta_rad = wrap_angle(pose.theta_rad + dtheta);
  }
}

SampledPoseEstimator::SampledPoseEstimator(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                                           OdometryCorrection correction, const Pose2& start,
                                           const SampledPoseSettings& settings, RandomStream random)
    : name_(std::move(name)),
      geometry_(geometry),
      model_(model),
      correction_(correction),
      settings_(settings),
      random_(std::move(random)),
      samples_(std::vector<Pose2>(settings.count, start)),
      mean_(start) {}

void SampledPoseEstimator::on_encoder(const EncoderReading& reading) {
  if (previous_) {
    const OdometryIncrement step = wheel_increment(geometry_, *previous_, reading, correction_);
    odometry_now_ = integrate_increment(odometry_now_, step.delta_s_m, step.delta_theta_rad, OdometryIntegration::kArc);
    travelled_since_move_m_ += std::abs(step.delta_s_m);
    turned_since_move_rad_ += std::abs(step.delta_theta_rad);
    if (travelled_since_move_m_ >= settings_.update_distance_m || turned_since_move_rad_ >= settings_.update_angle_rad) {
      move_samples();
    }
  }
  previous_ = reading;
}

void SampledPoseEstimator::move_samples(bool refresh) {
  // §3.4: the odometry's net motion as one extended move, its direction α
  // taken relative to the heading so it applies to samples of any heading.
  SampledMotion motion;
  motion.increment = increment_between(odometry_at_move_, odometry_now_);
  motion.travelled_m = travelled_since_move_m_;
  motion.turned_rad = turned_since_move_rad_;
  sample_motion(samples_, motion, model_, random_);
  if (refresh) refresh_estimate();
  odometry_at_move_ = odometry_now_;
  travelled_since_move_m_ = 0.0;
  turned_since_move_rad_ = 0.0;
}

void SampledPoseEstimator::refresh_estimate() {
  mean_ = samples_.mean();
  covariance_ = samples_.covariance_about(mean_);
}

Pose2 SampledPoseEstimator::pose_map_base() const {
  // The set's mean carried along by the odometry not yet applied to it.
  return mean_.compose(odometry_at_move_.between(odometry_now_));
}

}  // namespace driftlab
