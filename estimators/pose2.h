// SPDX-License-Identifier: Apache-2.0
// Planar poses (x, y, θ) in SI units, REP-103 axes (x forward, y left,
// θ counter-clockwise). Composition follows the notes' §6.1.4: a pose is the
// transform from its own frame into the frame it is expressed in.
#pragma once

namespace driftlab {

// Wraps an angle into (-π, π]; used wherever a difference of headings is taken.
double wrap_angle(double angle_rad);

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;

  // X_a_c = X_a_b ∘ X_b_c: `other` is expressed in this pose's frame.
  Pose2 compose(const Pose2& other) const;
  // X_b_a from X_a_b.
  Pose2 inverse() const;
  // X_this_other = this⁻¹ ∘ other: `other` seen from this pose's frame.
  Pose2 between(const Pose2& other) const;
  // Euclidean distance between the positions.
  double distance_to(const Pose2& other) const;
};

}  // namespace driftlab
