// SPDX-License-Identifier: Apache-2.0
#include "estimators/odometry_error_model.h"

#include <cmath>
#include <cstdio>

namespace driftlab {

namespace {
constexpr double kDegPerRad = 180.0 / M_PI;
}

std::string OdometryErrorModel::validate() const {
  const std::pair<const char*, double> fields[] = {{"k_range_m2_per_m", k_range_m2_per_m},
                                                   {"k_turn_rad2_per_rad", k_turn_rad2_per_rad},
                                                   {"k_drift_rad2_per_m", k_drift_rad2_per_m}};
  for (const auto& [name, value] : fields) {
    if (!(std::isfinite(value) && value >= 0.0)) return std::string(name) + " must be a finite number >= 0";
  }
  return {};
}

double OdometryErrorModel::range_variance_m2(double distance_m) const {
  return k_range_m2_per_m * std::abs(distance_m);
}

double OdometryErrorModel::heading_variance_rad2(double distance_m, double turned_rad) const {
  return k_turn_rad2_per_rad * std::abs(turned_rad) + k_drift_rad2_per_m * std::abs(distance_m);
}

// deg² per deg: (rad²·(180/π)²) per (rad·180/π).
double OdometryErrorModel::k_turn_deg2_per_deg() const { return k_turn_rad2_per_rad * kDegPerRad; }
double OdometryErrorModel::k_drift_deg2_per_m() const { return k_drift_rad2_per_m * kDegPerRad * kDegPerRad; }

std::string OdometryErrorModel::describe() const {
  char text[256];
  std::snprintf(text, sizeof text,
                "kR = %.4g m²/m (%.4g mm²/m), kθ = %.4g rad²/rad (%.4g deg²/deg), kD = %.4g rad²/m (%.4g deg²/m)",
                k_range_m2_per_m, k_range_mm2_per_m(), k_turn_rad2_per_rad, k_turn_deg2_per_deg(),
                k_drift_rad2_per_m, k_drift_deg2_per_m());
  return text;
}

}  // namespace driftlab
