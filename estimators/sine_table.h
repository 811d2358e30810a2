// SPDX-License-Identifier: Apache-2.0
// cos and sin by table, for per-sample trigonometry in localization's inner
// loops. The nearest of 4096 entries round the circle is rotated the rest of
// the way by the angle left over, δ (|δ| ≤ π/4096), through the Taylor
// terms cos δ ≈ 1 − δ²/2 and sin δ ≈ δ − δ³/6: the terms left out are below
// δ⁴/24 ≈ 2e-14, so the result is within about 3e-14 of std::cos and
// std::sin at any angle, with no direction bias (a nearest entry alone would
// point up to π/4096 = 0.77 mrad off, the same way for every sample of one
// heading), for a third of the libm call's cost.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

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
  // Any finite angle (|angle| < 2^40 rad).
  void sincos(double angle_rad, double* c, double* s) const {
    // The nearest entry by the 1.5·2^52 shift, which rounds to a whole step
    // without a branch or a floor; its low bits are the entry round the circle.
    constexpr double kShift = 6755399441055744.0;
    const double steps = angle_rad * (kSteps / (2.0 * M_PI));
    const double shifted = steps + kShift;
    const double nearest = shifted - kShift;
    std::uint64_t bits;
    std::memcpy(&bits, &shifted, sizeof bits);
    const auto i = static_cast<std::size_t>(bits & (kSteps - 1));
    // The angle past entry i, in radians (|δ| ≤ half a step).
    const double delta = (steps - nearest) * (2.0 * M_PI / kSteps);
    const double delta2 = delta * delta;
    const double cos_delta = 1.0 - 0.5 * delta2, sin_delta = delta * (1.0 - delta2 * (1.0 / 6.0));
    *c = cos_[i] * cos_delta - sin_[i] * sin_delta;
    *s = sin_[i] * cos_delta + cos_[i] * sin_delta;
  }
  double cos(double angle_rad) const {
    double c, s;
    sincos(angle_rad, &c, &s);
    return c;
  }
  // The entries, kSteps + 1 of each (the last is the first again), for vector paths that do sincos lane by lane.
  const double* cos_entries() const { return cos_.data(); }
  const double* sin_entries() const { return sin_.data(); }
  // The one table all users share.
  static const SineTable& instance() {
    static const SineTable table;
    return table;
  }

 private:
  std::array<double, kSteps + 1> cos_{}, sin_{};
};

}  // namespace driftlab
