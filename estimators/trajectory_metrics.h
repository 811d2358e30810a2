// SPDX-License-Identifier: Apache-2.0
// Accuracy of an estimated trajectory against ground truth, both in the map
// frame and sampled at the same instants. No alignment is applied: an
// estimator that starts from the known initial pose must stay in the map frame.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimators/trajectory.h"

namespace driftlab {

struct TrajectoryMetrics {
  // Root-mean-square position error over all samples (absolute trajectory error).
  double ate_rmse_m = 0.0;
  // Relative pose error over stretches of `rpe_segment_m` of true travel,
  // root-mean-square, divided by the stretch length. NaN when the robot
  // travelled less than one stretch.
  double rpe_trans_m_per_m = 0.0;
  double rpe_rot_rad_per_m = 0.0;
  double final_position_error_m = 0.0;
  double final_heading_error_rad = 0.0;  // |wrapped difference|
  double max_position_error_m = 0.0;
  double max_heading_error_rad = 0.0;
  // For estimators with a covariance (NaN otherwise): the normalized
  // estimation error squared eᵀC⁻¹e over (x, y, θ), averaged over every
  // sample, and at the last sample; and the fraction of the samples whose
  // true position lies inside the 95% error ellipse. A degenerate sample
  // (normalized_error_squared +∞) is the worst case: NEES +∞, outside.
  double nees_mean = 0.0;
  double nees_final = 0.0;
  double in_95_ellipse_fraction = 0.0;
  // How many samples were degenerate, for a gate to bound (max: 0).
  double degenerate_covariance_samples = 0.0;
  // Localization (§5): the estimate has converged from the first sample
  // after which its error stays under 0.3 m and 10° to the end of the run.
  // `converged` is 1 when that happened (the last sample is within both),
  // else 0; the time is from the run's first sample, and the ATE is over the
  // samples from then on (both NaN when it never converged).
  double converged = 0.0;
  double convergence_time_s = 0.0;
  double ate_after_convergence_m = 0.0;
  double truth_path_length_m = 0.0;

  // Every metric by the name a scenario's `expect:` block uses, in a fixed order.
  std::vector<std::pair<std::string, double>> named_values() const;
  static const std::vector<std::string>& names();
};

// Whether a metric of names() is one of localization's (converged,
// convergence_time_s, ate_after_convergence_m): reported and bounded for a
// localizing estimate only.
bool is_convergence_metric(const std::string& name);

// eᵀC⁻¹e for e = estimate − truth (θ wrapped), C's variance along each of
// its axes taken as at least the resolution, (10 µm)² or (10 µrad)², so a
// known start scores 0. +∞ (degenerate) when C is not finite, symmetric and
// positive semi-definite, when the error along a direction C claims below
// the resolution exceeds 0.1 mm or 0.1 mrad (a filter certain of what is
// wrong, samples on a line), or when the product overflows.
double normalized_error_squared(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& covariance);

// Requires truth.size() == estimate.size() > 0 and equal time stamps, and
// `covariances` empty or of the same size; throws std::invalid_argument otherwise.
// With covariances, `nees_per_sample` (if given) receives each sample's NEES
// (without, it is left empty).
constexpr double kConvergedPositionError_m = 0.3;
constexpr double kConvergedHeadingError_rad = 10.0 * 3.14159265358979323846 / 180.0;

// Every metric NaN: an estimate with no truth to score it against.
TrajectoryMetrics unscored_metrics();

// The metrics above computed sample by sample, so that a run of any length is
// scored without keeping its trajectories: it holds running sums and, for the
// RPE, the samples of the last stretch of travel. compute_trajectory_metrics
// is this over two whole trajectories, so both give the same bits.
class TrajectoryMetricsAccumulator {
 public:
  explicit TrajectoryMetricsAccumulator(double rpe_segment_m = 1.0);  // throws std::invalid_argument unless > 0

  // Adds the next sample (stamps must increase, and be equal for truth and
  // estimate); returns its NEES (NaN without a covariance, +∞ where it is degenerate).
  double add(const TimedPose& truth, const TimedPose& estimate, const Eigen::Matrix3d* covariance = nullptr);

  std::size_t samples() const { return samples_; }
  // The metrics of the samples so far; throws std::invalid_argument when there are none.
  TrajectoryMetrics metrics() const;

 private:
  struct RpeStart {
    double path_length_m;
    Pose2 truth, estimate;
  };
  double rpe_segment_m_;
  std::size_t samples_ = 0;
  double first_t_s_ = 0.0;
  Pose2 last_truth_;
  double path_length_m_ = 0.0;
  double sum_sq_m2_ = 0.0;
  double max_position_error_m_ = 0.0, max_heading_error_rad_ = 0.0;
  double final_position_error_m_ = 0.0, final_heading_error_rad_ = 0.0;
  // Convergence: the samples since the last one outside the bounds.
  std::size_t settled_samples_ = 0;
  double settled_from_t_s_ = 0.0;
  double settled_sq_m2_ = 0.0;
  std::vector<RpeStart> rpe_open_;  // starts whose stretch has not yet been travelled, oldest first
  std::size_t rpe_open_first_ = 0;  // rpe_open_[0, first) are closed, compacted now and then
  double rpe_trans_sq_ = 0.0, rpe_rot_sq_ = 0.0;
  std::size_t rpe_pairs_ = 0;
  bool has_covariance_ = false;
  double nees_sum_ = 0.0, nees_final_ = 0.0;
  std::size_t nees_count_ = 0, inside_ = 0, degenerate_ = 0;
};

TrajectoryMetrics compute_trajectory_metrics(const Trajectory& truth, const Trajectory& estimate,
                                             const std::vector<Eigen::Matrix3d>& covariances = {},
                                             double rpe_segment_m = 1.0,
                                             std::vector<double>* nees_per_sample = nullptr);

}  // namespace driftlab
