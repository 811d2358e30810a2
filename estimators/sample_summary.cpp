// SPDX-License-Identifier: Apache-2.0
#include "estimators/sample_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "estimators/statistics.h"

namespace driftlab {

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty() || !(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("percentile needs values and 0 <= p <= 1");
  const double rank = p * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(rank));
  if (below + 1 >= sorted.size()) return sorted.back();
  return sorted[below] + (rank - static_cast<double>(below)) * (sorted[below + 1] - sorted[below]);
}

SampleSummary summarize(const std::vector<double>& values, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("summarize needs 0 < confidence < 1");
  SampleSummary s;
  std::vector<double> finite;
  finite.reserve(values.size());
  for (const double v : values) {
    if (std::isfinite(v)) {
      finite.push_back(v);
    } else {
      ++s.non_finite;
      s.infinite += std::isinf(v);
    }
  }
  s.count = finite.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (finite.empty()) {
    s.mean = s.standard_deviation = s.median = s.p5 = s.p95 = s.min = s.max = s.mean_low = s.mean_high = nan;
    return s;
  }
  double sum = 0.0;
  for (const double v : finite) sum += v;
  const double n = static_cast<double>(finite.size());
  s.mean = sum / n;
  double squares = 0.0;
  for (const double v : finite) squares += (v - s.mean) * (v - s.mean);
  s.standard_deviation = finite.size() > 1 ? std::sqrt(squares / (n - 1.0)) : nan;
  std::sort(finite.begin(), finite.end());
  s.min = finite.front();
  s.max = finite.back();
  s.median = percentile(finite, 0.5);
  s.p5 = percentile(finite, 0.05);
  s.p95 = percentile(finite, 0.95);
  if (finite.size() > 1) {
    const double half_width = student_t_quantile(0.5 + 0.5 * confidence, n - 1.0) * s.standard_deviation / std::sqrt(n);
    s.mean_low = s.mean - half_width;
    s.mean_high = s.mean + half_width;
  } else {
    s.mean_low = s.mean_high = nan;
  }
  return s;
}

Proportion wilson_interval(std::size_t successes, std::size_t trials, double confidence) {
  if (successes > trials) throw std::invalid_argument("wilson_interval: more successes than trials");
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("wilson_interval needs 0 < confidence < 1");
  Proportion p;
  p.successes = successes;
  p.trials = trials;
  if (trials == 0) {
    p.rate = std::numeric_limits<double>::quiet_NaN();
    p.low = 0.0;
    p.high = 1.0;
    return p;
  }
  const double n = static_cast<double>(trials);
  const double z = normal_quantile(0.5 + 0.5 * confidence);
  p.rate = static_cast<double>(successes) / n;
  const double centre = (p.rate + z * z / (2.0 * n)) / (1.0 + z * z / n);
  const double half = z / (1.0 + z * z / n) * std::sqrt(p.rate * (1.0 - p.rate) / n + z * z / (4.0 * n * n));
  // At 0 or n successes one end is exactly 0 or 1; rounding must not move it.
  p.low = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  p.high = successes == trials ? 1.0 : std::min(1.0, centre + half);
  return p;
}

}  // namespace driftlab
