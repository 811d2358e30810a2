// SPDX-License-Identifier: Apache-2.0
#include "estimators/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace driftlab {

bool is_convergence_metric(const std::string& name) {
  return name == "converged" || name == "convergence_time_s" || name == "ate_after_convergence_m";
}

const std::vector<std::string>& TrajectoryMetrics::names() {
  static const std::vector<std::string> kNames = {
      "ate_rmse_m",           "rpe_trans_m_per_m",       "rpe_rot_rad_per_m",
      "final_position_error_m", "final_heading_error_rad", "max_position_error_m",
      "max_heading_error_rad", "nees_mean", "nees_final", "in_95_ellipse_fraction",
      "converged",            "convergence_time_s",      "ate_after_convergence_m", "degenerate_covariance_samples"};
  return kNames;
}

std::vector<std::pair<std::string, double>> TrajectoryMetrics::named_values() const {
  const double values[] = {ate_rmse_m,           rpe_trans_m_per_m,       rpe_rot_rad_per_m,
                           final_position_error_m, final_heading_error_rad, max_position_error_m,
                           max_heading_error_rad, nees_mean, nees_final, in_95_ellipse_fraction,
                           converged,            convergence_time_s,      ate_after_convergence_m, degenerate_covariance_samples};
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < names().size(); ++i) out.emplace_back(names()[i], values[i]);
  return out;
}

TrajectoryMetrics unscored_metrics() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TrajectoryMetrics m;
  m.ate_rmse_m = m.rpe_trans_m_per_m = m.rpe_rot_rad_per_m = m.final_position_error_m = m.final_heading_error_rad = nan;
  m.max_position_error_m = m.max_heading_error_rad = m.nees_mean = m.nees_final = m.in_95_ellipse_fraction = nan;
  m.converged = m.convergence_time_s = m.ate_after_convergence_m = m.truth_path_length_m = nan;
  m.degenerate_covariance_samples = nan;
  return m;
}

// The resolution of a score: 10 µm and 10 µrad, about an encoder tick and
// above the simulator's contact jitter (µm), neither of which the notes'
// error model holds. A covariance may claim less (a known start, the first
// moves of a set of samples) where the error is that small too: it is
// scored as if it claimed the resolution.
constexpr double kResolution = 1e-5;
constexpr double kResolutionVariance = kResolution * kResolution;
// A direction claimed below the resolution is degenerate where the error
// along it exceeds ten resolutions (0.1 mm, 0.1 mrad): the claim is then
// certainly wrong, and no NEES says by how much.
constexpr double kDegenerateError = 10.0 * kResolution;

namespace {

template <int N>
double error_squared(const Eigen::Matrix<double, N, 1>& e, const Eigen::Matrix<double, N, N>& covariance) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!e.allFinite() || !covariance.allFinite()) return inf;
  // Symmetric to rounding: a covariance that is not is no covariance.
  const double scale = covariance.cwiseAbs().maxCoeff();
  if (!((covariance - covariance.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) return inf;
  // The usual case, every variance above the resolution: the Cholesky solve
  // alone. Its diagonal gives the determinant, and the smallest variance is
  // at least det / (trace / (N − 1))^(N − 1) (the others' product is at most
  // that, by the means' inequality): a bound at no cost beyond the solve.
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(covariance);
  if (llt.info() == Eigen::Success) {
    const double root_det = llt.matrixLLT().diagonal().prod();
    if (root_det * root_det >= kResolutionVariance * std::pow(covariance.trace() / (N - 1), N - 1)) {
      const double d2 = e.dot(llt.solve(e));
      return std::isfinite(d2) ? d2 : inf;
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eigen(covariance);
  if (eigen.info() != Eigen::Success) return inf;
  const Eigen::Matrix<double, N, 1> along = eigen.eigenvectors().transpose() * e;
  double d2 = 0.0;
  for (int i = 0; i < N; ++i) {
    const double variance = eigen.eigenvalues()(i);
    // Negative beyond rounding: not positive semi-definite.
    if (variance < -1e-9 * scale) return inf;
    if (variance < kResolutionVariance && std::abs(along(i)) > kDegenerateError) return inf;
    d2 += along(i) * along(i) / std::max(variance, kResolutionVariance);
  }
  return std::isfinite(d2) ? d2 : inf;
}

}  // namespace

double normalized_error_squared(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& covariance) {
  const Eigen::Vector3d e(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m,
                          wrap_angle(estimate.theta_rad - truth.theta_rad));
  return error_squared<3>(e, covariance);
}

namespace {
// Mahalanobis distance² of the position error in the x-y block, by the same rule.
double position_error_squared(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& covariance) {
  const Eigen::Vector2d e(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m);
  return error_squared<2>(e, Eigen::Matrix2d(covariance.topLeftCorner<2, 2>()));
}
}  // namespace

TrajectoryMetricsAccumulator::TrajectoryMetricsAccumulator(double rpe_segment_m) : rpe_segment_m_(rpe_segment_m) {
  if (!(rpe_segment_m > 0.0)) throw std::invalid_argument("rpe_segment_m must be > 0");
}

double TrajectoryMetricsAccumulator::add(const TimedPose& truth, const TimedPose& estimate,
                                         const Eigen::Matrix3d* covariance) {
  if (truth.t_s != estimate.t_s) throw std::invalid_argument("trajectory metrics need samples at the same instants");
  if (samples_ == 0) {
    first_t_s_ = truth.t_s;
    has_covariance_ = covariance != nullptr;
  } else {
    path_length_m_ += last_truth_.distance_to(truth.pose);
  }
  if (has_covariance_ != (covariance != nullptr)) {
    throw std::invalid_argument("trajectory metrics need a covariance for every sample or for none");
  }
  last_truth_ = truth.pose;
  ++samples_;

  const double position_error = truth.pose.distance_to(estimate.pose);
  const double heading_error = std::abs(wrap_angle(estimate.pose.theta_rad - truth.pose.theta_rad));
  const double squared_error_m2 = position_error * position_error;
  sum_sq_m2_ += squared_error_m2;
  if (!(position_error < kConvergedPositionError_m && heading_error < kConvergedHeadingError_rad)) {
    settled_samples_ = 0;
    settled_sq_m2_ = 0.0;
  } else {
    if (settled_samples_ == 0) settled_from_t_s_ = truth.t_s;
    ++settled_samples_;
    settled_sq_m2_ += squared_error_m2;
  }
  max_position_error_m_ = std::max(max_position_error_m_, position_error);
  max_heading_error_rad_ = std::max(max_heading_error_rad_, heading_error);
  final_position_error_m_ = position_error;
  final_heading_error_rad_ = heading_error;

  // RPE: this sample ends the stretch of every open start it is one stretch
  // of true travel from (the first such sample for each), then opens its own.
  while (rpe_open_first_ < rpe_open_.size() && path_length_m_ - rpe_open_[rpe_open_first_].path_length_m >= rpe_segment_m_) {
    const RpeStart& start = rpe_open_[rpe_open_first_++];
    const double stretch_m = path_length_m_ - start.path_length_m;
    const Pose2 error = start.truth.between(truth.pose).between(start.estimate.between(estimate.pose));
    const double trans = std::hypot(error.x_m, error.y_m) / stretch_m;
    const double rot = std::abs(error.theta_rad) / stretch_m;
    rpe_trans_sq_ += trans * trans;
    rpe_rot_sq_ += rot * rot;
    ++rpe_pairs_;
  }
  if (rpe_open_first_ > 1024 && 2 * rpe_open_first_ > rpe_open_.size()) {
    rpe_open_.erase(rpe_open_.begin(), rpe_open_.begin() + static_cast<std::ptrdiff_t>(rpe_open_first_));
    rpe_open_first_ = 0;
  }
  rpe_open_.push_back({path_length_m_, truth.pose, estimate.pose});

  if (!covariance) return std::numeric_limits<double>::quiet_NaN();
  // Every sample counts: a degenerate one (NEES +∞) makes the mean +∞ and lies outside the ellipse.
  const double nees = normalized_error_squared(truth.pose, estimate.pose, *covariance);
  nees_final_ = nees;
  nees_sum_ += nees;
  ++nees_count_;
  degenerate_ += !std::isfinite(nees);
  const double chi2_2_95 = -2.0 * std::log(0.05);  // χ²₂ 95% quantile
  inside_ += position_error_squared(truth.pose, estimate.pose, *covariance) <= chi2_2_95;
  return nees;
}

TrajectoryMetrics TrajectoryMetricsAccumulator::metrics() const {
  if (samples_ == 0) throw std::invalid_argument("trajectory metrics need two non-empty trajectories of equal length");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TrajectoryMetrics m;
  m.ate_rmse_m = std::sqrt(sum_sq_m2_ / static_cast<double>(samples_));
  m.truth_path_length_m = path_length_m_;
  m.max_position_error_m = max_position_error_m_;
  m.max_heading_error_rad = max_heading_error_rad_;
  m.final_position_error_m = final_position_error_m_;
  m.final_heading_error_rad = final_heading_error_rad_;
  m.rpe_trans_m_per_m = rpe_pairs_ ? std::sqrt(rpe_trans_sq_ / static_cast<double>(rpe_pairs_)) : nan;
  m.rpe_rot_rad_per_m = rpe_pairs_ ? std::sqrt(rpe_rot_sq_ / static_cast<double>(rpe_pairs_)) : nan;
  m.converged = settled_samples_ > 0 ? 1.0 : 0.0;
  m.convergence_time_s = m.ate_after_convergence_m = nan;
  if (settled_samples_ > 0) {
    m.convergence_time_s = settled_from_t_s_ - first_t_s_;
    m.ate_after_convergence_m = std::sqrt(settled_sq_m2_ / static_cast<double>(settled_samples_));
  }
  m.nees_mean = m.nees_final = m.in_95_ellipse_fraction = m.degenerate_covariance_samples = nan;
  if (has_covariance_) {
    m.nees_final = nees_final_;
    m.nees_mean = nees_sum_ / static_cast<double>(nees_count_);
    m.in_95_ellipse_fraction = static_cast<double>(inside_) / static_cast<double>(nees_count_);
    m.degenerate_covariance_samples = static_cast<double>(degenerate_);
  }
  return m;
}

TrajectoryMetrics compute_trajectory_metrics(const Trajectory& truth, const Trajectory& estimate,
                                             const std::vector<Eigen::Matrix3d>& covariances, double rpe_segment_m,
                                             std::vector<double>* nees_per_sample) {
  if (truth.empty() || truth.size() != estimate.size()) {
    throw std::invalid_argument("trajectory metrics need two non-empty trajectories of equal length");
  }
  if (!covariances.empty() && covariances.size() != truth.size()) {
    throw std::invalid_argument("trajectory metrics need one covariance per sample");
  }
  TrajectoryMetricsAccumulator accumulator(rpe_segment_m);
  if (nees_per_sample) nees_per_sample->clear();
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double nees = accumulator.add(truth[i], estimate[i], covariances.empty() ? nullptr : &covariances[i]);
    if (nees_per_sample && !covariances.empty()) nees_per_sample->push_back(nees);
  }
  return accumulator.metrics();
}

}  // namespace driftlab
