// Accuracy of an estimated trajectory against ground truth, both in the map
// frame and sampled at the same instants. No alignment is applied: an
// estimator that starts from the known initial pose must stay in the map frame.
#pragma once

#include <string>
#include <utility>
#include <vector>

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
  double truth_path_length_m = 0.0;

  // Every metric by the name a scenario's `expect:` block uses, in a fixed order.
  std::vector<std::pair<std::string, double>> named_values() const;
  static const std::vector<std::string>& names();
};

// Requires truth.size() == estimate.size() > 0 and equal time stamps; throws
// std::invalid_argument otherwise.
TrajectoryMetrics compute_trajectory_metrics(const Trajectory& truth, const Trajectory& estimate,
                                             double rpe_segment_m = 1.0);

}  // namespace driftlab
