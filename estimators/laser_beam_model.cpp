// SPDX-License-Identifier: Apache-2.0
#include "estimators/laser_beam_model.h"

#include <cmath>
#include <stdexcept>

#include "estimators/statistics.h"

namespace driftlab {

std::string LaserBeamModelParameters::validate() const {
  const double weights[] = {z_hit, z_short, z_max, z_rand};
  const char* names[] = {"z_hit", "z_short", "z_max", "z_rand"};
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!(weights[i] >= 0.0 && weights[i] <= 1.0)) return std::string(names[i]) + " must lie in [0, 1]";
    sum += weights[i];
  }
  if (!(std::abs(sum - 1.0) <= 1e-9)) return "z_hit + z_short + z_max + z_rand must be 1, got " + std::to_string(sum);
  if (!(range_max_m > 0.0 && range_max_m <= 1000.0)) return "range_max_m must be > 0 and <= 1000";
  if (!(sigma_hit_m > 0.0 && sigma_hit_m <= range_max_m)) return "sigma_hit_m must be > 0 and at most range_max_m";
  if (!(lambda_short_per_m > 0.0 && lambda_short_per_m <= 1000.0)) return "lambda_short_per_m must be > 0 and <= 1000";
  return "";
}

LaserBeamModel::LaserBeamModel(const LaserBeamModelParameters& parameters) : p_(parameters) {
  if (const std::string problem = p_.validate(); !problem.empty()) throw std::invalid_argument("laser beam model: " + problem);
}

namespace {
bool surface_within(double z_true_m, double range_max_m) { return z_true_m < range_max_m; }
}  // namespace

double LaserBeamModel::density(double z_m, double z_true_m) const {
  const double m = p_.range_max_m;
  if (!(z_m >= 0.0 && z_m < m)) return 0.0;
  double p = p_.z_rand / m;
  const bool surface = surface_within(z_true_m, m);
  // The short part runs over [0, z*], or [0, z_max] without a surface.
  const double short_end = surface ? z_true_m : m;
  if (z_m <= short_end && short_end > 0.0) {
    const double eta = 1.0 / (1.0 - std::exp(-p_.lambda_short_per_m * short_end));
    p += p_.z_short * eta * p_.lambda_short_per_m * std::exp(-p_.lambda_short_per_m * z_m);
  }
  if (surface) {
    const double s = p_.sigma_hit_m;
    const double in_range = normal_cdf((m - z_true_m) / s) - normal_cdf(-z_true_m / s);
    const double u = (z_m - z_true_m) / s;
    p += p_.z_hit * std::exp(-0.5 * u * u) / (std::sqrt(2.0 * M_PI) * s * in_range);
  }
  return p;
}

double LaserBeamModel::max_range_mass(double z_true_m) const {
  return p_.z_max + (surface_within(z_true_m, p_.range_max_m) ? 0.0 : p_.z_hit);
}

double LaserBeamModel::likelihood(double z_m, double z_true_m) const {
  return z_m >= p_.range_max_m ? max_range_mass(z_true_m) : density(z_m, z_true_m);
}

double LaserBeamModel::mass_between(double a_m, double b_m, double z_true_m) const {
  const double m = p_.range_max_m;
  a_m = std::max(0.0, a_m), b_m = std::min(m, b_m);
  if (!(b_m > a_m)) return 0.0;
  double mass = p_.z_rand * (b_m - a_m) / m;
  const bool surface = surface_within(z_true_m, m);
  const double short_end = surface ? z_true_m : m;
  if (a_m < short_end && short_end > 0.0) {
    const double l = p_.lambda_short_per_m;
    mass += p_.z_short * (std::exp(-l * a_m) - std::exp(-l * std::min(b_m, short_end))) / (1.0 - std::exp(-l * short_end));
  }
  if (surface) {
    const double s = p_.sigma_hit_m;
    const double in_range = normal_cdf((m - z_true_m) / s) - normal_cdf(-z_true_m / s);
    mass += p_.z_hit * (normal_cdf((b_m - z_true_m) / s) - normal_cdf((a_m - z_true_m) / s)) / in_range;
  }
  return mass;
}

double LaserBeamModel::sample(double z_true_m, RandomStream& random, LaserReturnKind* kind) const {
  const double m = p_.range_max_m;
  const bool surface = surface_within(z_true_m, m);
  const double u = random.uniform01();
  LaserReturnKind k;
  double z;
  if (u < p_.z_hit) {
    k = LaserReturnKind::kHit;
    if (!surface) {
      z = m;
    } else {
      // The truncated normal by rejection: σ ≤ z_max keeps the acceptance above a third.
      do {
        z = random.normal(z_true_m, p_.sigma_hit_m);
      } while (!(z >= 0.0 && z <= m));
      if (z >= m) z = std::nextafter(m, 0.0);
    }
  } else if (u < p_.z_hit + p_.z_short) {
    k = LaserReturnKind::kShort;
    const double end = surface ? z_true_m : m;
    const double l = p_.lambda_short_per_m;
    // The inverse of the truncated exponential's distribution function.
    z = -std::log1p(-random.uniform01() * (1.0 - std::exp(-l * end))) / l;
    z = std::min(z, std::nextafter(m, 0.0));
  } else if (u < p_.z_hit + p_.z_short + p_.z_max) {
    k = LaserReturnKind::kMaxRange;
    z = m;
  } else {
    k = LaserReturnKind::kRandom;
    z = random.uniform01() * m;
  }
  if (kind) *kind = k;
  return z;
}

}  // namespace driftlab
