// SPDX-License-Identifier: Apache-2.0
#include "estimators/trajectory_alignment.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace driftlab {

namespace {

Eigen::Matrix2d rotation_matrix(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

}  // namespace

Eigen::Vector2d Similarity2::apply(const Eigen::Vector2d& p) const {
  return scale * (rotation_matrix(rotation_rad) * p) + translation_m;
}

Pose2 Similarity2::apply(const Pose2& pose) const {
  const Eigen::Vector2d p = apply(Eigen::Vector2d(pose.x_m, pose.y_m));
  return {p.x(), p.y(), wrap_angle(pose.theta_rad + rotation_rad)};
}

Eigen::Matrix3d Similarity2::apply_covariance(const Eigen::Matrix3d& covariance) const {
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J.topLeftCorner<2, 2>() = scale * rotation_matrix(rotation_rad);
  return J * covariance * J.transpose();
}

Similarity2 umeyama_alignment(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                              bool with_scale) {
  if (from.size() != to.size()) throw std::invalid_argument("alignment: the trajectories must be matched pose by pose");
  if (from.size() < 2) throw std::invalid_argument("alignment: needs at least two matched poses");
  const double n = static_cast<double>(from.size());
  Eigen::Vector2d mean_from = Eigen::Vector2d::Zero(), mean_to = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) mean_from += from[i], mean_to += to[i];
  mean_from /= n, mean_to /= n;
  // Umeyama (36)-(38): the variance of `from` and the cross-covariance Σ = (1/n) Σ (to − μ_to)(from − μ_from)ᵀ.
  double variance_from = 0.0;
  Eigen::Matrix2d cross = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector2d a = from[i] - mean_from, b = to[i] - mean_to;
    variance_from += a.squaredNorm();
    cross += b * a.transpose();
  }
  variance_from /= n, cross /= n;
  if (!(variance_from > 0.0)) throw std::invalid_argument("alignment: the estimate's matched positions are all one point");
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Umeyama (39)-(40): S flips the last axis when UVᵀ would be a reflection.
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(1, 1) = -1.0;
  const Eigen::Matrix2d R = svd.matrixU() * S * svd.matrixV().transpose();
  Similarity2 out;
  out.rotation_rad = std::atan2(R(1, 0), R(0, 0));
  // Umeyama (42): c = tr(DS) / σ²_from.
  out.scale = with_scale ? (svd.singularValues().asDiagonal() * S).trace() / variance_from : 1.0;
  out.translation_m = mean_to - out.scale * (R * mean_from);  // Umeyama (41)
  return out;
}

Similarity2 align_trajectory(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate,
                             TrajectoryAlignment how) {
  if (truth.size() != estimate.size()) throw std::invalid_argument("alignment: the trajectories must be matched pose by pose");
  Similarity2 out;
  switch (how) {
    case TrajectoryAlignment::kNone:
      break;
    case TrajectoryAlignment::kOrigin: {
      if (truth.empty()) throw std::invalid_argument("alignment: needs a matched pose");
      // truth₀ = T ∘ estimate₀, so T = truth₀ ∘ estimate₀⁻¹.
      const Pose2 T = truth.front().compose(estimate.front().inverse());
      out.rotation_rad = T.theta_rad;
      out.translation_m = {T.x_m, T.y_m};
      break;
    }
    case TrajectoryAlignment::kSe2:
    case TrajectoryAlignment::kSim2: {
      std::vector<Eigen::Vector2d> from, to;
      for (std::size_t i = 0; i < truth.size(); ++i) {
        from.emplace_back(estimate[i].x_m, estimate[i].y_m);
        to.emplace_back(truth[i].x_m, truth[i].y_m);
      }
      out = umeyama_alignment(from, to, how == TrajectoryAlignment::kSim2);
      break;
    }
  }
  return out;
}

}  // namespace driftlab
