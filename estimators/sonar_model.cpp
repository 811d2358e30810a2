// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "estimators/statistics.h"

namespace driftlab {

namespace {

double log_add(double a, double b) {  // log(e^a + e^b)
  if (a < b) std::swap(a, b);
  if (a == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

double log_or_minus_infinity(double x) { return x > 0.0 ? std::log(x) : -std::numeric_limits<double>::infinity(); }

// log P(Z > z) for a standard normal Z, past where the tail underflows by
// the asymptotic series of the Mills ratio (relative error < 1e-9 at z ≥ 30).
double log_normal_upper_tail(double z) {
  if (z < 30.0) return std::log(normal_cdf(-z));
  const double inverse_z2 = 1.0 / (z * z);
  return -0.5 * z * z - std::log(z) - 0.5 * std::log(2.0 * M_PI) +
         std::log1p(inverse_z2 * (-1.0 + inverse_z2 * (3.0 - 15.0 * inverse_z2)));
}

}  // namespace

std::string SonarModelParameters::validate() const {
  const std::pair<const char*, double> positive[] = {{"max_range_m", max_range_m},
                                                     {"range_sigma_m", range_sigma_m},
                                                     {"reflection_limit_rad", reflection_limit_rad}};
  for (const auto& [name, value] : positive) {
    if (!(std::isfinite(value) && value > 0.0)) return std::string(name) + " must be a finite number > 0";
  }
  const std::pair<const char*, double> non_negative[] = {{"false_positive_rate_per_m", false_positive_rate_per_m},
                                                         {"multi_reflection_rate_per_m", multi_reflection_rate_per_m}};
  for (const auto& [name, value] : non_negative) {
    if (!(std::isfinite(value) && value >= 0.0)) return std::string(name) + " must be a finite number >= 0";
  }
  // A wider echo is no range reading; the bound also sizes the likelihood
  // row, which tabulates d up to 10σ past the max range.
  if (range_sigma_m > max_range_m) return "range_sigma_m must not exceed max_range_m";
  if (!std::isfinite(beta_at_zero) || !std::isfinite(beta_slope_per_m)) return "beta_at_zero and beta_slope_per_m must be finite";
  if (!(uniform_weight >= 0.0 && uniform_weight <= 1.0)) return "uniform_weight must lie in [0, 1]";
  if (!(min_range_m >= 0.0 && min_range_m < max_range_m)) return "min_range_m must lie in [0, max_range_m)";
  return {};
}

double SonarModelParameters::beta(double d_m) const {
  // No surface (d = ∞) with no slope is β0, not 0·∞.
  return std::clamp(beta_at_zero + (beta_slope_per_m == 0.0 ? 0.0 : beta_slope_per_m * d_m), 0.0, 1.0);
}

SonarModel::SonarModel(const SonarModelParameters& parameters) : p_(parameters) {
  const std::string problem = p_.validate();
  if (!problem.empty()) throw std::invalid_argument("sonar model: " + problem);
}

double SonarModel::echo_cdf(double s, double d) const {
  // β(d)·P(s_min ≤ echo ≤ s) for an echo ~ N(d, σ²); its mass below the
  // minimum range arrives while the receiver is blanked and is lost.
  const double sigma = p_.range_sigma_m;
  return p_.beta(d) * std::max(0.0, normal_cdf((s - d) / sigma) - normal_cdf((p_.min_range_m - d) / sigma));
}

double SonarModel::no_false_positive(double s, double d) const {
  // False positives come at rate λF between the minimum range and the target.
  return std::exp(-p_.false_positive_rate_per_m * std::max(0.0, std::min(s, d) - p_.min_range_m));
}

double SonarModel::on_axis_survival(double s, double d) const {
  return no_false_positive(s, d) * (1.0 - echo_cdf(s, d));
}

double SonarModel::on_axis_density(double s, double d) const {
  const double sigma = p_.range_sigma_m;
  const double echo = p_.beta(d) * std::exp(-0.5 * (s - d) * (s - d) / (sigma * sigma)) / (std::sqrt(2.0 * M_PI) * sigma);
  if (s < d) return (p_.false_positive_rate_per_m * (1.0 - echo_cdf(s, d)) + echo) * no_false_positive(s, d);
  return echo * no_false_positive(s, d);  // Eq 5-10, second line
}

double SonarModel::off_axis_survival(double s, double d) const {
  // The multi-reflection comes at d + Exp(λR); one due before the minimum
  // range is lost, so it is first heard from a = max(d, s_min).
  const double a = std::max(d, p_.min_range_m);
  if (s <= a) return no_false_positive(s, d);
  const double lambda = p_.multi_reflection_rate_per_m;
  return no_false_positive(s, d) * (1.0 - (std::exp(-lambda * (a - d)) - std::exp(-lambda * (s - d))));
}

double SonarModel::off_axis_density(double s, double d) const {
  if (s < d) return p_.false_positive_rate_per_m * no_false_positive(s, d);
  if (s < p_.min_range_m) return 0.0;
  return p_.multi_reflection_rate_per_m * std::exp(-p_.multi_reflection_rate_per_m * (s - d)) * no_false_positive(s, d);
}

double SonarModel::density(double s_m, double d_m, double incidence_rad) const {
  if (!(s_m >= p_.min_range_m && s_m < p_.max_range_m)) return 0.0;
  const double w = off_axis_share(incidence_rad);
  const double model = (1.0 - w) * on_axis_density(s_m, d_m) + w * off_axis_density(s_m, d_m);
  return (1.0 - p_.uniform_weight) * model + p_.uniform_weight / (p_.max_range_m - p_.min_range_m);
}

double SonarModel::max_range_mass(double d_m, double incidence_rad) const {
  const double m = p_.max_range_m;
  const double w = off_axis_share(incidence_rad);
  const double model = (1.0 - w) * on_axis_survival(m, d_m) + w * off_axis_survival(m, d_m);
  return (1.0 - p_.uniform_weight) * model;
}

double SonarModel::sample(double d_m, double incidence_rad, RandomStream& random, SonarReturnKind* kind) const {
  SonarReturnKind unused;
  if (!kind) kind = &unused;
  const double m = p_.max_range_m, s_min = p_.min_range_m;
  if (random.uniform01() < p_.uniform_weight) {
    *kind = SonarReturnKind::kUniform;
    return s_min + (m - s_min) * random.uniform01();
  }
  const double never = std::numeric_limits<double>::infinity();
  const auto exponential = [&](double rate) { return rate > 0.0 ? -std::log(1.0 - random.uniform01()) / rate : never; };
  // The receiver is blanked below the minimum range: false positives start
  // there, and an echo due earlier is lost.
  double false_positive = s_min + exponential(p_.false_positive_rate_per_m);
  if (false_positive >= d_m) false_positive = never;  // no false positives past the target
  double echo = never;
  SonarReturnKind echo_kind = SonarReturnKind::kDirect;
  if (random.uniform01() < off_axis_share(incidence_rad)) {
    echo = d_m + exponential(p_.multi_reflection_rate_per_m);
    echo_kind = SonarReturnKind::kMultiReflection;
  } else if (random.uniform01() < p_.beta(d_m)) {
    echo = random.normal(d_m, p_.range_sigma_m);
  }
  if (echo < s_min) echo = never;
  const double reading = std::min(false_positive, echo);
  if (reading >= m) {
    *kind = SonarReturnKind::kMaxRange;
    return m;
  }
  *kind = false_positive <= echo ? SonarReturnKind::kFalsePositive : echo_kind;
  return reading;
}

double SonarModel::likelihood(double s_m, double d_m, double incidence_rad) const {
  return s_m >= p_.max_range_m ? max_range_mass(d_m, incidence_rad) : density(s_m, d_m, incidence_rad);
}

double SonarModel::log_no_false_positive(double s, double d) const {
  return -p_.false_positive_rate_per_m * std::max(0.0, std::min(s, d) - p_.min_range_m);
}

double SonarModel::log_on_axis_density(double s, double d) const {
  const double sigma = p_.range_sigma_m, z = (s - d) / sigma;
  const double log_echo = log_or_minus_infinity(p_.beta(d)) - 0.5 * z * z - std::log(std::sqrt(2.0 * M_PI) * sigma);
  if (!(s < d)) return log_echo + log_no_false_positive(s, d);  // Eq 5-10, second line
  // Before the echo 1 − G(s) ≥ 1 − β/2: no underflow there.
  const double log_false_positive = log_or_minus_infinity(p_.false_positive_rate_per_m * (1.0 - echo_cdf(s, d)));
  return log_add(log_false_positive, log_echo) + log_no_false_positive(s, d);
}

double SonarModel::log_off_axis_density(double s, double d) const {
  if (s < d) return log_or_minus_infinity(p_.false_positive_rate_per_m) + log_no_false_positive(s, d);
  if (s < p_.min_range_m) return -std::numeric_limits<double>::infinity();
  const double lambda = p_.multi_reflection_rate_per_m;
  return log_or_minus_infinity(lambda) - lambda * (s - d) + log_no_false_positive(s, d);
}

double SonarModel::log_on_axis_survival(double d) const {
  // 1 − G(m) = (1 − β) + β·(P(echo > m) + P(echo < s_min)), each term kept as a log.
  const double m = p_.max_range_m, sigma = p_.range_sigma_m, beta = p_.beta(d);
  const double log_beta = log_or_minus_infinity(beta);
  const double missed = log_or_minus_infinity(1.0 - beta);
  const double late = log_beta + log_normal_upper_tail((m - d) / sigma);
  const double early = log_beta + log_normal_upper_tail((d - p_.min_range_m) / sigma);
  return log_add(missed, log_add(late, early)) + log_no_false_positive(m, d);
}

double SonarModel::log_off_axis_survival(double d) const {
  // 1 − (e^{−λR(a−d)} − e^{−λR(m−d)}), as off_axis_survival, without the cancellation.
  const double m = p_.max_range_m, a = std::max(d, p_.min_range_m);
  if (m <= a) return log_no_false_positive(m, d);
  const double lambda = p_.multi_reflection_rate_per_m;
  return log_add(log_or_minus_infinity(-std::expm1(-lambda * (a - d))), -lambda * (m - d)) + log_no_false_positive(m, d);
}

void SonarModel::log_likelihood_ends(double s_m, double d_m, double* log_on_axis, double* log_off_axis) const {
  const double log_keep = std::log1p(-p_.uniform_weight);  // −∞ at a share of 1
  if (s_m >= p_.max_range_m) {
    *log_on_axis = log_keep + log_on_axis_survival(d_m);
    *log_off_axis = log_keep + log_off_axis_survival(d_m);
  } else if (!(s_m >= p_.min_range_m)) {
    *log_on_axis = *log_off_axis = -std::numeric_limits<double>::infinity();
  } else {
    const double log_uniform = log_or_minus_infinity(p_.uniform_weight / (p_.max_range_m - p_.min_range_m));
    *log_on_axis = log_add(log_keep + log_on_axis_density(s_m, d_m), log_uniform);
    *log_off_axis = log_add(log_keep + log_off_axis_density(s_m, d_m), log_uniform);
  }
}

void SonarModel::likelihood_ends(double s_m, double d_m, double* on_axis, double* off_axis) const {
  const double keep = 1.0 - p_.uniform_weight;
  if (s_m >= p_.max_range_m) {
    *on_axis = keep * on_axis_survival(p_.max_range_m, d_m);
    *off_axis = keep * off_axis_survival(p_.max_range_m, d_m);
  } else if (!(s_m >= p_.min_range_m)) {
    *on_axis = *off_axis = 0.0;
  } else {
    const double uniform = p_.uniform_weight / (p_.max_range_m - p_.min_range_m);
    *on_axis = keep * on_axis_density(s_m, d_m) + uniform;
    *off_axis = keep * off_axis_density(s_m, d_m) + uniform;
  }
}

}  // namespace driftlab
