// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_likelihood_row.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace driftlab {

SonarLikelihoodRow::SonarLikelihoodRow(const SonarModel& model, double d_step_m, int moment_levels)
    : model_(model),
      d_step_m_(d_step_m),
      inverse_step_(1.0 / d_step_m),
      inverse_limit_(1.0 / model.parameters().reflection_limit_rad),
      moment_levels_(moment_levels) {
  if (!(d_step_m > 0.0) || moment_levels == 1 || moment_levels < 0) {
    throw std::invalid_argument("sonar likelihood row: d step must be > 0 and moment levels 0 or >= 2");
  }
  // A surface past the max range still returns an echo before it (N(d, σ²)
  // reaches back): the row runs on to 10σ past it, beyond which the model no
  // longer depends on d (by less than Φ(−10) ≈ 8e-24), so a lookup there
  // takes the last value. σ ≤ the max range (SonarModelParameters) bounds it.
  const SonarModelParameters& p = model_.parameters();
  const auto steps = static_cast<std::size_t>(std::ceil((p.max_range_m + 10.0 * p.range_sigma_m) / d_step_m_));
  if (steps > kMostSteps) throw std::invalid_argument("sonar likelihood row: over " + std::to_string(kMostSteps) + " d steps");
  stride_ = steps + 2;  // d = 0 .. steps·step, and one more so the last index has a right neighbour
  last_ = static_cast<double>(steps);
  on_axis_log_.assign(stride_, 0.0);
  off_axis_log_.assign(stride_, 0.0);
  if (moment_levels_ > 0) tabulate_moments();
}

void SonarLikelihoodRow::log_ends(double s_m, double d_m, double* log_on, double* log_off) const {
  double on = 0.0, off = 0.0;
  model_.likelihood_ends(s_m, d_m, &on, &off);
  // Where the linear form underflows, the model's own logs: a positive
  // chance is never tabulated as none.
  if (!(on >= std::numeric_limits<double>::min() && off >= std::numeric_limits<double>::min())) {
    double exact_on = 0.0, exact_off = 0.0;
    model_.log_likelihood_ends(s_m, d_m, &exact_on, &exact_off);
    if (!(on >= std::numeric_limits<double>::min())) on = 0.0, *log_on = std::max(kLogOfZero, exact_on);
    if (!(off >= std::numeric_limits<double>::min())) off = 0.0, *log_off = std::max(kLogOfZero, exact_off);
  }
  if (on > 0.0) *log_on = std::log(on);
  if (off > 0.0) *log_off = std::log(off);
}

void SonarLikelihoodRow::tabulate_moments() {
  // Σ p·log p and Σ p·(log p)² over s at the cell midpoints of [0, m), each
  // with mass p(s)·step, and the max-range mass at s = m; normalized by the
  // mass summed, so the grid's rounding does not bias them. Each level's p
  // is the exact mix of the row's two ends at the grid's d.
  const std::size_t levels = static_cast<std::size_t>(moment_levels_);
  std::vector<double> mass(levels * stride_, 0.0), sum(levels * stride_, 0.0), sum_sq(levels * stride_, 0.0);
  std::vector<double> none_mass(levels, 0.0), none_sum(levels, 0.0), none_sum_sq(levels, 0.0);
  const double m = model_.parameters().max_range_m;
  const auto cells = static_cast<std::size_t>(std::ceil(m / d_step_m_));
  auto add = [](double p_on, double p_off, double w, double width, double* total, double* s1, double* s2) {
    const double p = (1.0 - w) * p_on + w * p_off;
    if (!(p > 0.0)) return;  // not below s_min
    const double log_p = std::log(p);
    *total += p * width, *s1 += p * width * log_p, *s2 += p * width * log_p * log_p;
  };
  std::vector<double> on(stride_), off(stride_);
  auto accumulate = [&](double s, double width) {
    for (std::size_t j = 0; j < stride_; ++j) model_.likelihood_ends(s, static_cast<double>(j) * d_step_m_, &on[j], &off[j]);
    double none_on = 0.0, none_off = 0.0;
    model_.likelihood_ends(s, std::numeric_limits<double>::infinity(), &none_on, &none_off);
    for (std::size_t l = 0; l < levels; ++l) {
      const double w = static_cast<double>(l) / static_cast<double>(levels - 1);
      for (std::size_t j = 0; j < stride_; ++j) {
        const std::size_t k = l * stride_ + j;
        add(on[j], off[j], w, width, &mass[k], &sum[k], &sum_sq[k]);
      }
      add(none_on, none_off, w, width, &none_mass[l], &none_sum[l], &none_sum_sq[l]);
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

void SonarLikelihoodRow::set_reading(double s_m, std::size_t part, std::size_t parts) {
  // The cell that holds s, by the same product a lookup takes (d·(1/step)),
  // not by j·step: where the two round apart (s = 0.29 lies at 28.999...
  // steps), the grid points each side of the step still hold their side's
  // value, d ≤ s at and below the cell, d > s above it.
  const bool echo = s_m < model_.parameters().max_range_m && s_m >= 0.0;
  const double step_position = echo ? s_m * inverse_step_ : 0.0;
  const std::size_t step_index = echo ? static_cast<std::size_t>(step_position) : static_cast<std::size_t>(-1);
  const double just_above = std::nextafter(s_m, std::numeric_limits<double>::infinity());
  for (std::size_t j = stride_ * part / parts, last = stride_ * (part + 1) / parts; j < last; ++j) {
    double d = static_cast<double>(j) * d_step_m_;
    if (echo) d = j <= step_index ? std::min(d, s_m) : std::max(d, just_above);
    log_ends(s_m, d, &on_axis_log_[j], &off_axis_log_[j]);
  }
  if (part != 0) return;
  model_.likelihood_ends(s_m, std::numeric_limits<double>::infinity(), &no_surface_[0], &no_surface_[1]);
  step_index_ = step_index;
  if (!echo) return;
  step_position_ = step_position;
  step_reading_m_ = s_m;
  // The model's d ≤ s side holds at s itself (the echo has come), its d > s
  // side from just above it.
  log_ends(s_m, s_m, &below_step_log_[0], &below_step_log_[1]);
  log_ends(s_m, just_above, &above_step_log_[0], &above_step_log_[1]);
}

double SonarLikelihoodRow::step_cell(double position, double d_m, double w) const {
  // Interpolate between the grid point and the model's value at s on the
  // sample's side of s (d ≤ s below, d > s above; position is monotone in
  // d, so each side's fraction lies in [0, 1]).
  auto end = [&](const std::vector<double>& row, int e) {
    const double lo = static_cast<double>(step_index_);
    if (d_m <= step_reading_m_) {
      const double span = step_position_ - lo;
      const double entry[2] = {row[step_index_], below_step_log_[e]};
      return fast_exp(interpolated(entry, span > 0.0 ? std::min(1.0, (position - lo) / span) : 0.0));
    }
    const double span = lo + 1.0 - step_position_;
    const double entry[2] = {above_step_log_[e], row[step_index_ + 1]};
    return fast_exp(interpolated(entry, span > 0.0 ? std::max(0.0, (position - step_position_) / span) : 0.0));
  };
  if (w == 0.0) return end(on_axis_log_, 0);
  if (w == 1.0) return end(off_axis_log_, 1);
  return (1.0 - w) * end(on_axis_log_, 0) + w * end(off_axis_log_, 1);
}

}  // namespace driftlab
