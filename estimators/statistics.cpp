// SPDX-License-Identifier: Apache-2.0
// The quantiles and the χ² and Student t laws come from Boost.Math
// (header-only, built into this library; nothing of Boost is in the
// installed headers). Boost reports what it cannot compute by throwing, and
// the checks here keep driftlab's own messages for the arguments a caller
// gets wrong. The normal CDF is the C library's erfc (Eq 3-10), as exact and
// seven times quicker than Boost's (28 against 204 ns on the machine of
// docs/benchmarks.md); the sonar likelihood tables evaluate it for every
// reading.
#include "estimators/statistics.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace driftlab {

double normal_cdf(double z) {
  if (std::isnan(z)) return z;
  if (std::isinf(z)) return z > 0.0 ? 1.0 : 0.0;
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal_quantile needs 0 < p < 1");
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

double chi_square_cdf(double x, double degrees_of_freedom) {
  if (!(degrees_of_freedom > 0.0) || !std::isfinite(degrees_of_freedom)) {
    throw std::invalid_argument("chi-square needs finite degrees of freedom > 0");
  }
  if (std::isnan(x)) return x;
  if (x <= 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return boost::math::cdf(boost::math::chi_squared_distribution<double>(degrees_of_freedom), x);
}

double chi_square_quantile(double p, double degrees_of_freedom) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("chi_square_quantile needs 0 < p < 1");
  if (!(degrees_of_freedom > 0.0) || !std::isfinite(degrees_of_freedom)) {
    throw std::invalid_argument("chi-square needs finite degrees of freedom > 0");
  }
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(degrees_of_freedom), p);
}

double student_t_cdf(double t, double degrees_of_freedom) {
  if (!(degrees_of_freedom > 0.0)) throw std::invalid_argument("Student's t needs degrees of freedom > 0");
  if (std::isnan(t)) return t;
  if (std::isinf(t)) return t > 0.0 ? 1.0 : 0.0;
  return boost::math::cdf(boost::math::students_t_distribution<double>(degrees_of_freedom), t);
}

double student_t_quantile(double p, double degrees_of_freedom) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("student_t_quantile needs 0 < p < 1");
  if (!(degrees_of_freedom > 0.0)) throw std::invalid_argument("Student's t needs degrees of freedom > 0");
  return boost::math::quantile(boost::math::students_t_distribution<double>(degrees_of_freedom), p);
}

double binomial_cdf(std::size_t k, std::size_t n, double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("binomial_cdf needs 0 <= p <= 1");
  if (k >= n) return 1.0;
  if (p == 0.0) return 1.0;
  if (p == 1.0) return 0.0;
  return boost::math::cdf(boost::math::binomial_distribution<double>(static_cast<double>(n), p), static_cast<double>(k));
}

double binomial_p_at_cdf(std::size_t k, std::size_t n, double probability) {
  if (!(probability > 0.0 && probability < 1.0)) throw std::invalid_argument("binomial_p_at_cdf needs 0 < probability < 1");
  if (k >= n) return 1.0;
  return boost::math::ibeta_inv(static_cast<double>(k) + 1.0, static_cast<double>(n - k), 1.0 - probability);
}

}  // namespace driftlab
