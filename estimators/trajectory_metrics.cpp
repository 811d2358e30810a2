#include "estimators/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace driftlab {

const std::vector<std::string>& TrajectoryMetrics::names() {
  static const std::vector<std::string> kNames = {
      "ate_rmse_m",           "rpe_trans_m_per_m",       "rpe_rot_rad_per_m",
      "final_position_error_m", "final_heading_error_rad", "max_position_error_m",
      "max_heading_error_rad", "nees_mean", "nees_final", "in_95_ellipse_fraction",
      "converged",            "convergence_time_s",      "ate_after_convergence_m"};
  return kNames;
}

std::vector<std::pair<std::string, double>> TrajectoryMetrics::named_values() const {
  const double values[] = {ate_rmse_m,           rpe_trans_m_per_m,       rpe_rot_rad_per_m,
                           final_position_error_m, final_heading_error_rad, max_position_error_m,
                           max_heading_error_rad, nees_mean, nees_final, in_95_ellipse_fraction,
                           converged,            convergence_time_s,      ate_after_convergence_m};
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
  return m;
}

// Variances below (1 µm)² or (1 µrad)² are numerical dust (a set of identical
// samples, a covariance that has not grown yet), not an estimate of error.
constexpr double kSmallestVariance = 1e-12;

double normalized_error_squared(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& covariance) {
  const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
  if (llt.info() != Eigen::Success || !(covariance.diagonal().minCoeff() > kSmallestVariance)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Eigen::Vector3d e(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m,
                          wrap_angle(estimate.theta_rad - truth.theta_rad));
  return e.dot(llt.solve(e));
}

namespace {
// Mahalanobis distance² of the position error in the x-y block, NaN if singular.
double position_error_squared(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& covariance) {
  const Eigen::Matrix2d C = covariance.topLeftCorner<2, 2>();
  const Eigen::LLT<Eigen::Matrix2d> llt(C);
  if (llt.info() != Eigen::Success || !(C.diagonal().minCoeff() > kSmallestVariance)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Eigen::Vector2d e(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m);
  return e.dot(llt.solve(e));
}
}  // namespace

TrajectoryMetrics compute_trajectory_metrics(const Trajectory& truth, const Trajectory& estimate,
                                             const std::vector<Eigen::Matrix3d>& covariances, double rpe_segment_m,
                                             std::vector<double>* nees_per_sample) {
  if (truth.empty() || truth.size() != estimate.size()) {
    throw std::invalid_argument("trajectory metrics need two non-empty trajectories of equal length");
  }
  if (!covariances.empty() && covariances.size() != truth.size()) {
    throw std::invalid_argument("trajectory metrics need one covariance per sample");
  }
  if (!(rpe_segment_m > 0.0)) throw std::invalid_argument("rpe_segment_m must be > 0");
  const std::size_t n = truth.size();
  TrajectoryMetrics m;
  std::vector<double> path_length_m(n, 0.0);
  double sum_sq = 0.0;
  std::size_t settled_from = 0;  // the first sample after the last one outside the convergence bounds
  std::vector<double> squared_error_m2(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (truth[i].t_s != estimate[i].t_s) {
      throw std::invalid_argument("trajectory metrics need samples at the same instants");
    }
    if (i > 0) path_length_m[i] = path_length_m[i - 1] + truth[i - 1].pose.distance_to(truth[i].pose);
    const double position_error = truth[i].pose.distance_to(estimate[i].pose);
    const double heading_error =
        std::abs(wrap_angle(estimate[i].pose.theta_rad - truth[i].pose.theta_rad));
    sum_sq += position_error * position_error;
    squared_error_m2[i] = position_error * position_error;
    if (!(position_error < kConvergedPositionError_m && heading_error < kConvergedHeadingError_rad)) settled_from = i + 1;
    m.max_position_error_m = std::max(m.max_position_error_m, position_error);
    m.max_heading_error_rad = std::max(m.max_heading_error_rad, heading_error);
    m.final_position_error_m = position_error;
    m.final_heading_error_rad = heading_error;
  }
  m.ate_rmse_m = std::sqrt(sum_sq / static_cast<double>(n));
  m.truth_path_length_m = path_length_m.back();

  // RPE: for every start i, the first j whose true path is one stretch further.
  double trans_sq = 0.0, rot_sq = 0.0;
  std::size_t pairs = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    j = std::max(j, i);
    while (j < n && path_length_m[j] - path_length_m[i] < rpe_segment_m) ++j;
    if (j == n) break;
    const double stretch_m = path_length_m[j] - path_length_m[i];
    const Pose2 true_step = truth[i].pose.between(truth[j].pose);
    const Pose2 estimated_step = estimate[i].pose.between(estimate[j].pose);
    const Pose2 error = true_step.between(estimated_step);
    const double trans = std::hypot(error.x_m, error.y_m) / stretch_m;
    const double rot = std::abs(error.theta_rad) / stretch_m;
    trans_sq += trans * trans;
    rot_sq += rot * rot;
    ++pairs;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.converged = settled_from < n ? 1.0 : 0.0;
  m.convergence_time_s = m.ate_after_convergence_m = nan;
  if (settled_from < n) {
    m.convergence_time_s = truth[settled_from].t_s - truth[0].t_s;
    double settled_sq = 0.0;
    for (std::size_t i = settled_from; i < n; ++i) settled_sq += squared_error_m2[i];
    m.ate_after_convergence_m = std::sqrt(settled_sq / static_cast<double>(n - settled_from));
  }
  m.rpe_trans_m_per_m = pairs ? std::sqrt(trans_sq / static_cast<double>(pairs)) : nan;
  m.rpe_rot_rad_per_m = pairs ? std::sqrt(rot_sq / static_cast<double>(pairs)) : nan;

  m.nees_mean = m.nees_final = m.in_95_ellipse_fraction = nan;
  if (!covariances.empty()) {
    const double chi2_2_95 = -2.0 * std::log(0.05);  // χ²₂ 95% quantile
    double nees_sum = 0.0;
    std::size_t nees_count = 0, ellipse_count = 0, inside = 0;
    if (nees_per_sample) nees_per_sample->assign(n, nan);
    for (std::size_t i = 0; i < n; ++i) {
      const double nees = normalized_error_squared(truth[i].pose, estimate[i].pose, covariances[i]);
      if (nees_per_sample) (*nees_per_sample)[i] = nees;
      if (i + 1 == n) m.nees_final = nees;
      if (std::isfinite(nees)) {
        nees_sum += nees;
        ++nees_count;
      }
      const double d2 = position_error_squared(truth[i].pose, estimate[i].pose, covariances[i]);
      if (std::isfinite(d2)) {
        ++ellipse_count;
        inside += d2 <= chi2_2_95;
      }
    }
    if (nees_count) m.nees_mean = nees_sum / static_cast<double>(nees_count);
    if (ellipse_count) m.in_95_ellipse_fraction = static_cast<double>(inside) / static_cast<double>(ellipse_count);
  }
  return m;
}

}  // namespace driftlab
