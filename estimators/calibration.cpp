// SPDX-License-Identifier: Apache-2.0
#include "estimators/calibration.h"

#include <cmath>
#include <stdexcept>

#include "estimators/statistics.h"

namespace driftlab {

CalibrationResult calibrate(const std::vector<CalibrationPair>& pairs, double nominal) {
  if (pairs.size() < 2) throw std::invalid_argument("calibration needs at least two measurements");
  if (!(std::abs(nominal) > 0.0)) throw std::invalid_argument("calibration needs a nonzero nominal value");
  CalibrationResult result;
  double sum = 0.0;
  for (const CalibrationPair& pair : pairs) {
    if (!(std::abs(pair.encoder) > 0.0) || !std::isfinite(pair.encoder) || !std::isfinite(pair.measured)) {
      throw std::invalid_argument("calibration pairs need finite values and a nonzero encoder value");
    }
    result.normalized.push_back(pair.measured * nominal / pair.encoder);
    sum += result.normalized.back();
  }
  const double n = static_cast<double>(pairs.size());
  result.mean_normalized = sum / n;
  double sum_sq = 0.0;
  for (const double x : result.normalized) sum_sq += (x - result.mean_normalized) * (x - result.mean_normalized);
  result.sample_variance = sum_sq / (n - 1.0);  // Eq 1-6
  result.systematic_scale = result.mean_normalized / nominal;
  result.variance_per_unit = result.sample_variance / std::abs(nominal);
  // (n − 1)s²/σ² ~ χ²(n − 1).
  result.variance_per_unit_low = (n - 1.0) * result.variance_per_unit / chi_square_quantile(0.975, n - 1.0);
  result.variance_per_unit_high = (n - 1.0) * result.variance_per_unit / chi_square_quantile(0.025, n - 1.0);
  // The mean of n normal values over its estimated standard error is
  // Student's t(n − 1): with §1.4.6's three measurements t = 4.30, not 1.96.
  const double half_width = student_t_quantile(0.975, n - 1.0) * std::sqrt(result.sample_variance / n) / std::abs(nominal);
  result.systematic_scale_low = result.systematic_scale - half_width;
  result.systematic_scale_high = result.systematic_scale + half_width;
  return result;
}

}  // namespace driftlab
