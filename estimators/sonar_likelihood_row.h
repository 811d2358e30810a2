// SPDX-License-Identifier: Apache-2.0
// One sonar reading's likelihood p(s | d, φ) (§5.4) tabulated over the d
// that samples can see, so that a filter weighs thousands of samples by a
// lookup and an interpolation instead of evaluating the model (normal CDFs
// and exponentials) for each (Eq 5-4).
//
// The model is linear in its off-axis share w(φ) (§5.4.3):
//   p(s | d, φ) = (1 − w)·p(s | d, 0) + w·p(s | d, limit),
// so the row holds just the two ends, as logs, for d on a fixed step from 0
// to the maximum range, plus the values for no surface within range. A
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
#include <vector>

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
  // get tabulated moments; the likelihood itself needs no levels.
  SonarLikelihoodRow(const SonarModel& model, double d_step_m = 0.01, int moment_levels = 9);

  // Tabulates the row for a reading s (the max range counts as no echo).
  void set_reading(double s_m);

  // p(s | d, φ) for the reading set last (a density for an echo, a
  // probability for the max range); `surface` false means nothing within range.
  // Inline: the filter's inner loop.
  double likelihood(bool surface, double d_m, double incidence_rad) const {
    const double w = std::min(1.0, std::abs(incidence_rad) * inverse_limit_);  // model_.off_axis_share, by a product
    if (!surface) return (1.0 - w) * no_surface_[0] + w * no_surface_[1];
    double position = d_m * inverse_step_;
    if (position >= last_) position = last_;
    const auto index = static_cast<std::size_t>(position);
    const double fraction = position - static_cast<double>(index);
    if (index == step_index_) return step_cell(position, w);
    if (w == 0.0) return std::exp(interpolated(&on_axis_log_[index], fraction));
    if (w == 1.0) return std::exp(interpolated(&off_axis_log_[index], fraction));
    return (1.0 - w) * std::exp(interpolated(&on_axis_log_[index], fraction)) +
           w * std::exp(interpolated(&off_axis_log_[index], fraction));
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
  // likelihood() in the cell that holds the reading, at `position` (in steps).
  double step_cell(double position, double w) const;
  // log p at `fraction` of the way from entry[0] to entry[1]; equal ends
  // (−∞ where the model gives no chance) come back as they are.
  static double interpolated(const double* entry, double fraction) {
    return entry[0] == entry[1] ? entry[0] : entry[0] + fraction * (entry[1] - entry[0]);
  }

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
  double below_step_log_[2] = {0.0, 0.0}, above_step_log_[2] = {0.0, 0.0};
  std::vector<LogLikelihoodMoments> moments_;
  std::vector<LogLikelihoodMoments> no_surface_moments_;
};

}  // namespace driftlab
