// SPDX-License-Identifier: Apache-2.0
// The distributions the estimators, their tests and the sweeps need: the
// standard normal (Eq 2-3, Eq 3-10), chi-square and Student's t laws, from
// Boost.Math: exact to near double precision.
#pragma once

#include <cstddef>

namespace driftlab {

// Φ(z) = (erf(z/√2) + 1)/2, Eq 3-10.
double normal_cdf(double z);
// Φ⁻¹(p) for 0 < p < 1.
double normal_quantile(double p);
// P(χ²_k ≤ x): the regularized lower incomplete gamma function P(k/2, x/2);
// 0 for x ≤ 0.
double chi_square_cdf(double x, double degrees_of_freedom);
// The x with P(χ²_k ≤ x) = p, 0 < p < 1.
double chi_square_quantile(double p, double degrees_of_freedom);
// P(T ≤ t) for Student's t with ν > 0 degrees of freedom, through the
// regularized incomplete beta function: P(|T| > t) = I_{ν/(ν+t²)}(ν/2, 1/2).
double student_t_cdf(double t, double degrees_of_freedom);
// The t with P(T ≤ t) = p, 0 < p < 1.
double student_t_quantile(double p, double degrees_of_freedom);
// P(K ≤ k) for K ~ Binomial(n, p), 0 ≤ p ≤ 1.
double binomial_cdf(std::size_t k, std::size_t n, double p);
// The success probability p with P(K ≤ k) = probability for K ~ Binomial(n,
// p), 0 < probability < 1: the regularized incomplete beta function's
// inverse, p = I⁻¹(k + 1, n − k; 1 − probability); 1 for k ≥ n.
double binomial_p_at_cdf(std::size_t k, std::size_t n, double probability);

}  // namespace driftlab
