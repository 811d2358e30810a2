// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_likelihood_row.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace driftlab {

SonarLikelihoodRow::SonarLikelihoodRow(const SonarModel& model, double d_step_m, int share_levels)
    : model_(model),
      d_step_m_(d_step_m),
      inverse_step_(1.0 / d_step_m),
      share_levels_(share_levels) {
  if (!(d_step_m > 0.0) || share_levels < 2) {
    throw std::invalid_argument("sonar likelihood row: d step must be > 0 and share levels >= 2");
  }
  const auto steps = static_cast<std::size_t>(std::ceil(model_.parameters().max_range_m / d_step_m_));
  stride_ = steps + 2;  // d = 0 .. steps·step, and one more so the last index has a right neighbour
  last_ = static_cast<double>(steps);
  rows_.assign(static_cast<std::size_t>(share_levels_) * stride_, 0.0);
  no_surface_.assign(static_cast<std::size_t>(share_levels_), 0.0);
  tabulate_moments();
}

void SonarLikelihoodRow::tabulate_moments() {
  // Σ p·log p and Σ p·(log p)² over s at the cell midpoints of [0, m), each
  // with mass p(s)·step, and the max-range mass at s = m; normalized by the
  // mass summed, so the grid's rounding does not bias them.
  const std::size_t levels = static_cast<std::size_t>(share_levels_);
  std::vector<double> mass(levels * stride_, 0.0), sum(levels * stride_, 0.0), sum_sq(levels * stride_, 0.0);
  std::vector<double> none_mass(levels, 0.0), none_sum(levels, 0.0), none_sum_sq(levels, 0.0);
  const double m = model_.parameters().max_range_m;
  const auto cells = static_cast<std::size_t>(std::ceil(m / d_step_m_));
  auto accumulate = [&](double s, double width) {
    set_reading(s);
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const double p = std::exp(rows_[k]) * width;
      if (p > 0.0) mass[k] += p, sum[k] += p * rows_[k], sum_sq[k] += p * rows_[k] * rows_[k];  // not below s_min
    }
    for (std::size_t l = 0; l < levels; ++l) {
      const double p = std::exp(no_surface_[l]) * width;
      if (p > 0.0) none_mass[l] += p, none_sum[l] += p * no_surface_[l], none_sum_sq[l] += p * no_surface_[l] * no_surface_[l];
    }
  };
  for (std::size_t k = 0; k < cells; ++k) {
    const double from = static_cast<double>(k) * d_step_m_, to = std::min(m, from + d_step_m_);
    accumulate(0.5 * (from + to), to - from);
  }
  accumulate(m, 1.0);  // the max-range reading: a probability, not a density
  auto finish = [](double total, double s1, double s2) {
    const double mean = s1 / total;
    return LogLikelihoodMoments{mean, std::max(0.0, s2 / total - mean * mean)};
  };
  moments_.resize(levels * stride_);
  for (std::size_t k = 0; k < moments_.size(); ++k) moments_[k] = finish(mass[k], sum[k], sum_sq[k]);
  no_surface_moments_.resize(levels);
  for (std::size_t l = 0; l < levels; ++l) no_surface_moments_[l] = finish(none_mass[l], none_sum[l], none_sum_sq[l]);
}

void SonarLikelihoodRow::set_reading(double s_m) {
  const double limit = model_.parameters().reflection_limit_rad;
  // Each share level's log-likelihood at one d, written `stride` apart.
  auto fill = [&](double d, double* out, std::size_t stride) {
    const double on = model_.likelihood(s_m, d, 0.0), off = model_.likelihood(s_m, d, limit);
    for (int level = 0; level < share_levels_; ++level) {
      const double w = static_cast<double>(level) / (share_levels_ - 1);
      out[static_cast<std::size_t>(level) * stride] = std::log((1.0 - w) * on + w * off);
    }
  };
  for (std::size_t j = 0; j < stride_; ++j) fill(static_cast<double>(j) * d_step_m_, &rows_[j], stride_);
  fill(std::numeric_limits<double>::infinity(), no_surface_.data(), 1);
}

}  // namespace driftlab
