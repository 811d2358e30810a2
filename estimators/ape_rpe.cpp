// SPDX-License-Identifier: Apache-2.0
#include "estimators/ape_rpe.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace driftlab {

ErrorStatistics error_statistics(std::vector<double> errors) {
  ErrorStatistics s;
  s.count = errors.size();
  if (errors.empty()) return s;
  const double n = static_cast<double>(errors.size());
  double sum = 0.0, sse = 0.0;
  for (const double e : errors) sum += e, sse += e * e;
  s.mean = sum / n;
  s.sse = sse;
  s.rmse = std::sqrt(sse / n);
  double deviations = 0.0;
  for (const double e : errors) deviations += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(deviations / n);
  std::sort(errors.begin(), errors.end());
  s.min = errors.front();
  s.max = errors.back();
  const std::size_t mid = errors.size() / 2;
  s.median = errors.size() % 2 ? errors[mid] : 0.5 * (errors[mid - 1] + errors[mid]);
  return s;
}

PoseErrors absolute_pose_errors(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate) {
  if (truth.size() != estimate.size()) throw std::invalid_argument("APE: the trajectories must be matched pose by pose");
  PoseErrors out;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    out.translation_m.push_back(std::hypot(truth[i].x_m - estimate[i].x_m, truth[i].y_m - estimate[i].y_m));
    out.rotation_rad.push_back(std::abs(wrap_angle(estimate[i].theta_rad - truth[i].theta_rad)));
  }
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const std::vector<Pose2>& truth, double delta, RpeDelta unit) {
  if (!(delta > 0.0) || !std::isfinite(delta)) throw std::invalid_argument("RPE: delta must be > 0");
  std::vector<std::size_t> picked;
  if (unit == RpeDelta::kFrames) {
    if (delta != std::floor(delta)) throw std::invalid_argument("RPE: a delta in frames must be a whole number");
    const auto step = static_cast<std::size_t>(delta);
    for (std::size_t i = 0; i < truth.size(); i += step) picked.push_back(i);
  } else {
    double path_m = 0.0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (i > 0) path_m += truth[i].distance_to(truth[i - 1]);
      if (path_m >= delta) picked.push_back(i), path_m = 0.0;
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t k = 1; k < picked.size(); ++k) pairs.emplace_back(picked[k - 1], picked[k]);
  return pairs;
}

PoseErrors relative_pose_errors(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate,
                                const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  if (truth.size() != estimate.size()) throw std::invalid_argument("RPE: the trajectories must be matched pose by pose");
  PoseErrors out;
  for (const auto& [i, j] : pairs) {
    if (i >= truth.size() || j >= truth.size()) throw std::invalid_argument("RPE: a pair lies past the trajectories' end");
    const Pose2 E = truth[i].between(truth[j]).inverse().compose(estimate[i].between(estimate[j]));
    out.translation_m.push_back(std::hypot(E.x_m, E.y_m));
    out.rotation_rad.push_back(std::abs(E.theta_rad));
  }
  return out;
}

}  // namespace driftlab
