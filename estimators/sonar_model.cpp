// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "estimators/statistics.h"

namespace driftlab {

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
  if (!std::isfinite(beta_at_zero) || !std::isfinite(beta_slope_per_m)) return "beta_at_zero and beta_slope_per_m must be finite";
  if (!(uniform_weight >= 0.0 && uniform_weight <= 1.0)) return "uniform_weight must lie in [0, 1]";
  if (!(min_range_m >= 0.0 && min_range_m < max_range_m)) return "min_range_m must lie in [0, max_range_m)";
  return {};
}

double SonarModelParameters::beta(double d_m) const {
  return std::clamp(beta_at_zero + beta_slope_per_m * d_m, 0.0, 1.0);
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
