// SPDX-License-Identifier: Apache-2.0
#include "estimators/mean_difference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimators/sample_summary.h"
#include "estimators/statistics.h"

namespace driftlab {

namespace {

// Fills interval and p-value for an estimate with standard error `se`.
void finish(double se, double confidence, MeanDifference* d) {
  d->standard_error = se;
  if (se == 0.0) {
    d->low = d->high = d->difference;
    d->p_value = d->difference == 0.0 ? 1.0 : 0.0;
    return;
  }
  const double t_crit = student_t_quantile(0.5 + 0.5 * confidence, d->degrees_of_freedom);
  d->low = d->difference - t_crit * se;
  d->high = d->difference + t_crit * se;
  d->p_value = 2.0 * student_t_cdf(-std::abs(d->difference / se), d->degrees_of_freedom);
}

}  // namespace

MeanDifference paired_mean_difference(const std::vector<double>& a, const std::vector<double>& b, double confidence) {
  if (a.size() != b.size()) throw std::invalid_argument("paired_mean_difference needs as many values on both sides");
  std::vector<double> changes;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i])) changes.push_back(b[i] - a[i]);
  }
  if (changes.size() < 2) throw std::invalid_argument("paired_mean_difference needs two pairs of finite values");
  const SampleSummary s = summarize(changes, confidence);
  MeanDifference d;
  d.paired = true;
  d.count_a = d.count_b = s.count;
  d.difference = s.mean;
  d.degrees_of_freedom = static_cast<double>(s.count) - 1.0;
  finish(s.standard_deviation / std::sqrt(static_cast<double>(s.count)), confidence, &d);
  return d;
}

MeanDifference welch_mean_difference(const std::vector<double>& a, const std::vector<double>& b, double confidence) {
  const SampleSummary sa = summarize(a, confidence), sb = summarize(b, confidence);
  if (sa.count < 2 || sb.count < 2) throw std::invalid_argument("welch_mean_difference needs two finite values a side");
  MeanDifference d;
  d.count_a = sa.count;
  d.count_b = sb.count;
  d.difference = sb.mean - sa.mean;
  const double va = sa.standard_deviation * sa.standard_deviation / static_cast<double>(sa.count);
  const double vb = sb.standard_deviation * sb.standard_deviation / static_cast<double>(sb.count);
  const double se2 = va + vb;
  d.degrees_of_freedom = se2 > 0.0 ? se2 * se2 / (va * va / (static_cast<double>(sa.count) - 1.0) +
                                                   vb * vb / (static_cast<double>(sb.count) - 1.0))
                                   : static_cast<double>(sa.count + sb.count - 2);
  finish(std::sqrt(se2), confidence, &d);
  return d;
}

std::vector<double> holm_adjusted(const std::vector<double>& p_values) {
  std::vector<std::size_t> order(p_values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return p_values[x] < p_values[y]; });
  std::vector<double> adjusted(p_values.size());
  double running = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(order.size() - k) * p_values[order[k]]));
    adjusted[order[k]] = running;
  }
  return adjusted;
}

}  // namespace driftlab
