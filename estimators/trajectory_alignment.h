// SPDX-License-Identifier: Apache-2.0
// Aligning an estimated trajectory to the truth before scoring it, as evo
// does (evo_ape/evo_rpe --align, --correct_scale, --align_origin): a planar
// similarity found by Umeyama's least squares (S. Umeyama, "Least-squares
// estimation of transformation parameters between two point patterns", IEEE
// PAMI 13(4), 1991) over matched positions, or the rigid transform that puts
// the first estimated pose on the first true one. A simulation shares the
// truth's frame, so driftlab's own runs score unaligned.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "estimators/pose2.h"

namespace driftlab {

enum class TrajectoryAlignment {
  kNone,    // the estimate as it is
  kOrigin,  // the rigid transform taking the first estimated pose onto the first true one
  kSe2,     // Umeyama, rotation and translation
  kSim2,    // Umeyama with scale (a monocular estimate's unknown scale)
};

// p ↦ s·R(θ)·p + t on positions; a heading turns by θ.
struct Similarity2 {
  double scale = 1.0;
  double rotation_rad = 0.0;
  Eigen::Vector2d translation_m = Eigen::Vector2d::Zero();

  Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
  Pose2 apply(const Pose2& pose) const;
  // A covariance of (x, y, θ) carried along: J C Jᵀ with J = diag(s·R(θ), 1).
  Eigen::Matrix3d apply_covariance(const Eigen::Matrix3d& covariance) const;
};

// The similarity (with_scale) or rigid transform minimizing Σ |to_i − (s R from_i + t)|²
// over matched points (Umeyama's equations 40-42; a reflection is never returned).
// std::invalid_argument for fewer than two pairs, unequal counts, or `from`
// all at one point (no rotation is defined).
Similarity2 umeyama_alignment(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                              bool with_scale);

// The transform `how` finds taking `estimate` onto `truth`, matched pose by pose.
Similarity2 align_trajectory(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate,
                             TrajectoryAlignment how);

}  // namespace driftlab
