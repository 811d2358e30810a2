// SPDX-License-Identifier: Apache-2.0
// cos and sin by table, for per-sample trigonometry in localization's inner
// loops: 4096 steps round the circle put a point 0.2 m off a sample within
// 0.2 mm of where exact trigonometry puts it.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace driftlab {

class SineTable {
 public:
  static constexpr int kSteps = 4096;

  SineTable() {
    for (int i = 0; i <= kSteps; ++i) {
      const double a = 2.0 * M_PI * i / kSteps;
      cos_[static_cast<std::size_t>(i)] = std::cos(a);
      sin_[static_cast<std::size_t>(i)] = std::sin(a);
    }
  }
  // Any finite angle.
  void sincos(double angle_rad, double* c, double* s) const {
    double turns = angle_rad * (1.0 / (2.0 * M_PI));
    turns -= std::floor(turns);
    const auto i = static_cast<std::size_t>(turns * kSteps + 0.5);
    *c = cos_[i];
    *s = sin_[i];
  }
  double cos(double angle_rad) const {
    double c, s;
    sincos(angle_rad, &c, &s);
    return c;
  }
  // The one table all users share.
  static const SineTable& instance() {
    static const SineTable table;
    return table;
  }

 private:
  std::array<double, kSteps + 1> cos_{}, sin_{};
};

}  // namespace driftlab
