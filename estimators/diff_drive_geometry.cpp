// SPDX-License-Identifier: Apache-2.0
#include "estimators/diff_drive_geometry.h"

#include <cmath>
#include <sstream>

namespace driftlab {

namespace {
std::string positive_or_message(const char* field, double value) {
  if (std::isfinite(value) && value > 0.0) return {};
  std::ostringstream out;
  out << field << " must be a finite number > 0, got " << value;
  return out.str();
}
}  // namespace

std::string DiffDriveGeometry::validate() const {
  for (const auto& message : {positive_or_message("wheel_radius_m", wheel_radius_m),
                              positive_or_message("wheel_separation_m", wheel_separation_m),
                              positive_or_message("ticks_per_wheel_rev", ticks_per_wheel_rev),
                              positive_or_message("left_wheel_scale", left_wheel_scale),
                              positive_or_message("right_wheel_scale", right_wheel_scale)}) {
    if (!message.empty()) return message;
  }
  return {};
}

double DiffDriveGeometry::metres_per_tick() const {
  return 2.0 * M_PI * wheel_radius_m / ticks_per_wheel_rev;
}

double DiffDriveGeometry::ticks_to_metres(std::int64_t ticks) const {
  return static_cast<double>(ticks) * metres_per_tick();
}

}  // namespace driftlab
