// SPDX-License-Identifier: Apache-2.0
// One sonar reading's log-likelihood log p(s | d, φ) (§5.4) tabulated over
// the d and φ that samples can see, so that a filter weighs thousands of
// samples by a lookup and a linear interpolation instead of evaluating the
// model (normal CDFs and exponentials) for each (Eq 5-4, in logs).
//
// The model is linear in its off-axis share w(φ) (§5.4.3), so the row holds
// the log of (1−w)·p(s|d,0) + w·p(s|d,limit) for a few shares and d on a
// fixed step from 0 to the maximum range, plus the value for no surface
// within range. Interpolating log p in d is accurate to (step/σ)²/8 nats
// for the normal echo, 0.014 nats at the default 1 cm and σ = 3 cm, and to
// about four times that at the knee 4σ out where the normal's tail meets
// the floor of false positives and the uniform share. Off axis the model
// steps at d = s (no multi-reflection arrives before the surface): within
// one step of it the row blends the two sides.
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
  SonarLikelihoodRow(const SonarModel& model, double d_step_m = 0.01, int share_levels = 9);

  // Tabulates the row for a reading s (the max range counts as no echo).
  void set_reading(double s_m);
  // log p(s | d, φ) for the reading set last; `surface` false means nothing within range.
  double log_likelihood(bool surface, double d_m, double incidence_rad) const {
    if (!surface) return no_surface_[static_cast<std::size_t>(level_of(incidence_rad))];
    double position = d_m * inverse_step_;
    if (position >= last_) position = last_;
    const auto index = static_cast<std::size_t>(position);
    const double fraction = position - static_cast<double>(index);
    const double* row = &rows_[static_cast<std::size_t>(level_of(incidence_rad)) * stride_];
    return row[index] + fraction * (row[index + 1] - row[index]);
  }

  // The moments at the grid point nearest d (tabulated once, at construction,
  // by integrating over s on the same grid plus the max-range mass).
  LogLikelihoodMoments moments(bool surface, double d_m, double incidence_rad) const {
    const auto level = static_cast<std::size_t>(level_of(incidence_rad));
    if (!surface) return no_surface_moments_[level];
    const auto index = static_cast<std::size_t>(std::min(last_, d_m * inverse_step_ + 0.5));
    return moments_[level * stride_ + index];
  }

 private:
  void tabulate_moments();

  // The nearest tabulated level of the model's off-axis share.
  int level_of(double incidence_rad) const {
    return static_cast<int>(model_.off_axis_share(incidence_rad) * (share_levels_ - 1) + 0.5);
  }

  SonarModel model_;
  double d_step_m_;
  double inverse_step_;
  int share_levels_;
  std::size_t stride_;  // d values per share level
  double last_;         // the last d index that has a right neighbour
  std::vector<double> rows_;
  std::vector<double> no_surface_;
  std::vector<LogLikelihoodMoments> moments_;
  std::vector<LogLikelihoodMoments> no_surface_moments_;
};

}  // namespace driftlab
