// SPDX-License-Identifier: Apache-2.0
// One sonar reading's likelihood p(s | d, φ) (§5.4) tabulated over the d
// that samples can see, so that a filter weighs thousands of samples by a
// lookup and an interpolation instead of evaluating the model (normal CDFs
// and exponentials) for each (Eq 5-4).
//
// The model is linear in its off-axis share w(φ) (§5.4.3):
//   p(s | d, φ) = (1 − w)·p(s | d, 0) + w·p(s | d, limit),
// so the row holds just the two ends, as logs, for d on a fixed step from 0
// to 10σ past the maximum range, plus the values for no surface within range. A
// lookup interpolates each end's log in d and mixes the two in w exactly.
// Interpolating log p in d is accurate to (step/σ)²/8 nats for the normal
// echo, 0.014 nats at the default 1 cm and σ = 3 cm, and to about four times
// that at the knee 4σ out where the normal's tail meets the floor of false
// positives and the uniform share. The model steps at d = s (off axis no
// multi-reflection arrives before the surface; on axis the false positives
// stop there): the cell that holds s keeps each end's value on either side
// of it and interpolates on the sample's side only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "estimators/fast_exp.h"
#include "estimators/sonar_model.h"

namespace driftlab {

// The mean and variance of log p(s | d, φ) over readings s drawn from the
// model itself: what a filter whose pose is right expects a reading to score.
struct LogLikelihoodMoments {
  double mean = 0.0;
  double variance = 0.0;
};

class SonarLikelihoodRow {
 public:
  // `moment_levels` shares of the off-axis model (0, 1/(levels−1), ..., 1)
  // get tabulated moments (about 40 ms for nine); the likelihood itself
  // needs no levels, and with 0 there are no moments to ask for.
  SonarLikelihoodRow(const SonarModel& model, double d_step_m = 0.01, int moment_levels = 9);

  // Tabulates the row for a reading s (the max range counts as no echo).
  void set_reading(double s_m) { set_reading(s_m, 0, 1); }
  // The same in `parts` parts, for a filter that shares them out over
  // threads: calls for every part in [0, parts), in any order, each on any
  // thread, tabulate the same row (each part writes only its own values).
  void set_reading(double s_m, std::size_t part, std::size_t parts);

  // p(s | d, φ) for the reading set last (a density for an echo, a
  // probability for the max range); `surface` false means nothing within range.
  double likelihood(bool surface, double d_m, double incidence_rad) const {
    double p;
    likelihoods(1, &surface, &d_m, &incidence_rad, &p);
    return p;
  }
  // likelihood() of `count` echoes at once, the same values: the filter's
  // inner loop. Every echo's two ends are looked up, then the exponentials
  // of those its mix needs taken side by side, then mixed, with no branch
  // on the echo but for the rare one in the cell of the step (whether a
  // sample sees a surface, and how far, varies from sample to sample: a
  // branch on it would be mispredicted). Inline for that loop.
  void likelihoods(std::size_t count, const bool* surface, const double* d_m, const double* incidence_rad,
                   double* p) const {
    constexpr std::size_t kMost = 64;
    // Only the ends whose exponential the mix needs, packed: the on-axis
    // end of an echo at the reflection limit or past it (w = 1), the
    // off-axis end of one square on (w = 0) and both of no surface are left
    // out. A left-out end reads another's exponential or the 0 past the
    // last, finite either way, and its weight of 0 makes that 0: the mix
    // comes out bit for bit what it is with every end's exponential.
    double logs[2 * kMost + 1], share[kMost], position[kMost];
    std::uint8_t at_on[kMost], at_off[kMost];
    for (std::size_t first = 0; first < count; first += kMost) {
      const std::size_t n = std::min(kMost, count - first);
      std::size_t packed = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = first + i;
        const double w = std::min(1.0, std::abs(incidence_rad[k]) * inverse_limit_);  // model_.off_axis_share, by a product
        share[i] = w;
        // In [0, last] whatever d is (NaN included); no surface's value is replaced below.
        const double at = std::max(0.0, std::min(last_, d_m[k] * inverse_step_));
        position[i] = at;
        const auto index = static_cast<std::int32_t>(at);
        const double fraction = at - static_cast<double>(index);
        // Written always, kept (the slot taken) only when needed: no branch on the echo.
        at_on[i] = static_cast<std::uint8_t>(packed);
        logs[packed] = interpolated(&on_axis_log_[static_cast<std::size_t>(index)], fraction);
        packed += static_cast<std::size_t>(surface[k] && w < 1.0);
        at_off[i] = static_cast<std::uint8_t>(packed);
        logs[packed] = interpolated(&off_axis_log_[static_cast<std::size_t>(index)], fraction);
        packed += static_cast<std::size_t>(surface[k] && w > 0.0);
      }
      for (std::size_t j = 0; j < packed; ++j) logs[j] = fast_exp(logs[j]);
      logs[packed] = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = first + i;
        const double w = share[i];
        const double echo = (1.0 - w) * logs[at_on[i]] + w * logs[at_off[i]];
        const double none = (1.0 - w) * no_surface_[0] + w * no_surface_[1];
        p[k] = surface[k] ? echo : none;
        if (static_cast<std::size_t>(position[i]) == step_index_ && surface[k]) p[k] = step_cell(position[i], d_m[k], w);
      }
    }
  }
  double log_likelihood(bool surface, double d_m, double incidence_rad) const {
    return std::log(likelihood(surface, d_m, incidence_rad));
  }

  // The moments at the grid point nearest d and the share level nearest
  // w(φ) (tabulated once, at construction, by integrating over s on the same
  // grid plus the max-range mass): they set the recovery test's yardstick,
  // not the weights.
  LogLikelihoodMoments moments(bool surface, double d_m, double incidence_rad) const {
    const auto level = static_cast<std::size_t>(model_.off_axis_share(incidence_rad) * (moment_levels_ - 1) + 0.5);
    if (!surface) return no_surface_moments_[level];
    const auto index = static_cast<std::size_t>(std::min(last_, d_m * inverse_step_ + 0.5));
    return moments_[level * stride_ + index];
  }

 private:
  void tabulate_moments();
  // likelihood() in the cell that holds the reading, at `position` (in
  // steps): the side of the step by d itself, which d·(1/step) can round
  // onto s's own position from either side.
  double step_cell(double position, double d_m, double w) const;
  // log p at `fraction` of the way from entry[0] to entry[1]. The row
  // holds kLogOfZero where the model gives no chance, so equal ends come
  // back as they are and no end is −∞ (which would make NaN of the product).
  static double interpolated(const double* entry, double fraction) {
    return entry[0] + fraction * (entry[1] - entry[0]);
  }
  // Below log of the least double: its exponential is 0.
  static constexpr double kLogOfZero = -1e4;
  // d steps at most: 10 million (160 MB), a 1 cm step out to 100 km.
  static constexpr std::size_t kMostSteps = 10'000'000;
  // Each end's log p(s | d), floored at kLogOfZero.
  void log_ends(double s_m, double d_m, double* log_on, double* log_off) const;

  SonarModel model_;
  double d_step_m_;
  double inverse_step_;
  double inverse_limit_;  // 1 / the reflection limit
  int moment_levels_;
  std::size_t stride_;  // d values in a row
  double last_;         // the last d index that has a right neighbour
  std::vector<double> on_axis_log_, off_axis_log_;  // log p(s | d, 0) and log p(s | d, limit) by d
  double no_surface_[2] = {0.0, 0.0};               // p(s | ∞, 0) and p(s | ∞, limit)
  // The cell holding d = s (none for a max-range reading), and each end's
  // log at s (the d ≤ s side) and just above it.
  std::size_t step_index_ = static_cast<std::size_t>(-1);
  double step_position_ = 0.0;  // s in steps
  double step_reading_m_ = 0.0;  // s
  double below_step_log_[2] = {0.0, 0.0}, above_step_log_[2] = {0.0, 0.0};
  std::vector<LogLikelihoodMoments> moments_;
  std::vector<LogLikelihoodMoments> no_surface_moments_;
};

}  // namespace driftlab
