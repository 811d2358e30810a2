// SPDX-License-Identifier: Apache-2.0
#include "estimators/pose2.h"

#include <cmath>

namespace driftlab {

double wrap_angle(double angle_rad) {
  constexpr double kPi = M_PI;
  constexpr double kTwoPi = 2.0 * M_PI;
  if (angle_rad > -kPi && angle_rad <= kPi) return angle_rad;  // the usual case
  double wrapped = std::fmod(angle_rad + kPi, kTwoPi);
  if (wrapped <= 0.0) wrapped += kTwoPi;
  return wrapped - kPi;
}

Pose2 Pose2::compose(const Pose2& other) const {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  return {x_m + c * other.x_m - s * other.y_m, y_m + s * other.x_m + c * other.y_m,
          wrap_angle(theta_rad + other.theta_rad)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  return {-c * x_m - s * y_m, s * x_m - c * y_m, wrap_angle(-theta_rad)};
}

Pose2 Pose2::between(const Pose2& other) const { return inverse().compose(other); }

double Pose2::distance_to(const Pose2& other) const {
  return std::hypot(other.x_m - x_m, other.y_m - y_m);
}

}  // namespace driftlab
