// SPDX-License-Identifier: Apache-2.0
// The absolute and relative pose errors of a matched, aligned estimate, and
// their statistics, as evo defines them (evo.core.metrics, evo.core.filters),
// in the plane, so that a user can check one tool against the other:
//   APE_i = |p_truth,i − p_est,i| (translation), |θ_est,i − θ_truth,i| wrapped (rotation);
//   RPE_ij = E's translation norm and |E's angle|, E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j),
//            Q the truth, P the estimate, over pairs (i, j) picked on the truth.
// driftlab's own ATE and RPE per metre (trajectory_metrics.h) are kept apart.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "estimators/pose2.h"

namespace driftlab {

// evo's statistics of a set of errors (numpy's: std with divisor n).
struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0, sse = 0.0;
};
// Of an empty set: all zero, count 0.
ErrorStatistics error_statistics(std::vector<double> errors);

struct PoseErrors {
  std::vector<double> translation_m;
  std::vector<double> rotation_rad;
};

// APE over matched poses (truth[i] with estimate[i]); unequal sizes: std::invalid_argument.
PoseErrors absolute_pose_errors(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate);

// The pairs RPE is taken over, picked on the truth's poses: every `delta`-th
// pose (by frames: 0, δ, 2δ, ... each with the next), or (by metres) the poses
// at which the path travelled since the last one picked first reaches `delta`,
// each with the next (evo's filter_pairs_by_index and filter_pairs_by_path,
// consecutive pairs). std::invalid_argument for δ ≤ 0 (or 0 frames).
enum class RpeDelta { kFrames, kMetres };
std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const std::vector<Pose2>& truth, double delta, RpeDelta unit);

PoseErrors relative_pose_errors(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate,
                                const std::vector<std::pair<std::size_t, std::size_t>>& pairs);

}  // namespace driftlab
