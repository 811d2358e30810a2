// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_model.h"
#include "estimators/statistics.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

// ∫ density ds over [a, b) by Simpson's rule on n intervals.
double simpson(const SonarModel& model, double d, double phi, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = model.density(a, d, phi) + model.density(b - 1e-12 * (b - a), d, phi);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * model.density(a + i * h, d, phi);
  return sum * h / 3.0;
}

// ∫ density ds over [a, b), split where the density jumps or bends: at d
// (off axis it jumps there) and at the minimum range (nothing before it).
double mass_between(const SonarModel& model, double d, double phi, double a, double b, int n) {
  std::vector<double> cuts = {a};
  for (const double cut : {model.parameters().min_range_m, d}) {
    if (cut > a && cut < b) cuts.push_back(cut);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.push_back(b);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) sum += simpson(model, d, phi, cuts[i], cuts[i + 1], n);
  return sum;
}

double integral(const SonarModel& model, double d, double phi) {
  return mass_between(model, d, phi, 0.0, model.parameters().max_range_m, 100000);
}

SonarModelParameters with_minimum_range(double min_range_m) {
  SonarModelParameters p;
  p.min_range_m = min_range_m;
  return p;
}

TEST(SonarModel, DensityPlusMaxRangeMassIsOneAndNeverNegative) {
  // Without a minimum range and with the Polaroid's 15 cm.
  for (const double min_range : {0.0, 0.15}) {
    const SonarModel model(with_minimum_range(min_range));
    double worst = 0.0;
    for (const double d : {0.1, 0.2, 0.8, 2.0, 3.7, 4.95, 7.0}) {
      for (const double phi_deg : {0.0, 5.0, 10.0, 15.0, 40.0, -60.0}) {
        const double phi = phi_deg * M_PI / 180.0;
        const double total = integral(model, d, phi) + model.max_range_mass(d, phi);
        worst = std::max(worst, std::abs(total - 1.0));
        EXPECT_NEAR(total, 1.0, 1e-6) << "d " << d << ", phi " << phi_deg << ", min range " << min_range;
        EXPECT_GE(model.max_range_mass(d, phi), 0.0);
        for (double s = 0.0; s < 5.0; s += 0.01) ASSERT_GE(model.density(s, d, phi), 0.0) << s;
      }
    }
    std::cout << "[ figure ] sonar model, min range " << min_range << " m: worst |∫p + P(max) − 1| over 42 (d, φ) "
              << worst << "\n";
  }
}

TEST(SonarModel, ItsLogsAreTheLogsOfItsValuesAndStayFiniteWhereTheyUnderflow) {
  // Invented variants: no uniform share, a false positive rate that empties
  // the beam, a sure echo (β = 1, so only the normal's tail misses), a
  // minimum range, and no slope (β at d = ∞ is β0, not 0·∞).
  std::vector<SonarModelParameters> variants(5);
  variants[0].uniform_weight = 0.0;
  variants[1].uniform_weight = 0.0, variants[1].false_positive_rate_per_m = 400.0;
  variants[2].uniform_weight = 0.0, variants[2].beta_at_zero = 1.0, variants[2].beta_slope_per_m = 0.0;
  variants[3].min_range_m = 0.15, variants[3].uniform_weight = 0.0, variants[3].false_positive_rate_per_m = 0.0;
  variants[4].beta_slope_per_m = 0.0;
  int underflowed = 0;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const SonarModel model(variants[v]);
    for (const double s : {0.05, 0.16, 1.0, 2.5, 4.99, 5.0}) {
      for (const double d : {0.0, 0.1, 0.5, 1.0, 2.5, 4.0, 5.02, 6.0, double{INFINITY}}) {
        double on = 0.0, off = 0.0, log_on = 0.0, log_off = 0.0;
        model.likelihood_ends(s, d, &on, &off);
        model.log_likelihood_ends(s, d, &log_on, &log_off);
        for (const auto& [p, log_p] : {std::pair{on, log_on}, std::pair{off, log_off}}) {
          ASSERT_FALSE(std::isnan(log_p)) << "variant " << v << " s " << s << " d " << d;
          if (p >= 1e-300) {
            ASSERT_NEAR(log_p, std::log(p), 1e-9 * std::max(1.0, std::abs(log_p))) << "variant " << v << " s " << s << " d " << d;
          } else if (log_p > -std::numeric_limits<double>::infinity()) {
            // Lost by the linear form: too small for a double, or (a sure
            // echo's 1 − G) below its rounding next to 1.
            ++underflowed;
            ASSERT_LT(log_p, std::log(1e-16)) << "variant " << v << " s " << s << " d " << d;
          }
        }
      }
    }
  }
  // The linear form gives 0 for a chance the logs still carry: a normal echo
  // over 38σ away, e^{−400·s} false positives, a sure echo's missed tail.
  EXPECT_GT(underflowed, 20);
  // A tail by the asymptotic series and by erfc agree where both hold.
  SonarModelParameters sure;
  sure.beta_at_zero = 1.0, sure.beta_slope_per_m = 0.0, sure.uniform_weight = 0.0, sure.false_positive_rate_per_m = 0.0;
  const SonarModel model(sure);
  for (const double d : {5.0 - 29.9 * 0.03, 5.0 - 30.1 * 0.03}) {
    double on = 0.0, off = 0.0, log_on = 0.0, log_off = 0.0;
    model.likelihood_ends(5.0, d, &on, &off);
    model.log_likelihood_ends(5.0, d, &log_on, &log_off);
    EXPECT_NEAR(log_on, std::log(0.5 * std::erfc((5.0 - d) / 0.03 / std::sqrt(2.0))), 1e-8) << d;
  }
}

TEST(SonarModel, NothingIsHeardBeforeTheMinimumRange) {
  const SonarModel model(with_minimum_range(0.15));
  RandomStream random(5, "blanked");
  for (const double d : {0.05, 0.14, 0.3}) {
    for (double s = 0.0; s < 0.15; s += 0.005) ASSERT_EQ(model.density(s, d, 0.0), 0.0) << s;
    for (int i = 0; i < 20000; ++i) ASSERT_GE(model.sample(d, 0.0, random), 0.15);
  }
  // A wall closer than the minimum range is heard on axis only through the
  // tail of its echo past the blanking; no false positive comes past the
  // wall, so the rest is the max-range reading.
  const SonarModelParameters& p = model.parameters();
  const double heard = p.beta(0.05) * (1.0 - normal_cdf((0.15 - 0.05) / p.range_sigma_m));
  EXPECT_NEAR(model.max_range_mass(0.05, 0.0), (1.0 - p.uniform_weight) * (1.0 - heard), 1e-12);
  // Off axis its multi-reflection can still come back after the blanking.
  EXPECT_LT(model.max_range_mass(0.05, 0.5), 0.5);
}

TEST(SonarModel, BeyondTheTargetTheOnAxisDensityIsEq510sSecondLine) {
  SonarModelParameters p;
  p.uniform_weight = 0.0;
  const SonarModel model(p);
  const double d = 2.0, s = 2.02, sigma = p.range_sigma_m;
  const double normal = std::exp(-0.5 * (s - d) * (s - d) / (sigma * sigma)) / (std::sqrt(2.0 * M_PI) * sigma);
  EXPECT_NEAR(model.density(s, d, 0.0), p.beta(d) * normal * std::exp(-p.false_positive_rate_per_m * d), 1e-12);
  EXPECT_NEAR(p.beta(d), 0.85, 1e-15);
}

TEST(SonarModel, OnAxisPeaksAtTheTargetAndOffAxisDoesNot) {
  const SonarModelParameters p;
  const SonarModel model(p);
  // At s = d on axis: the normal's peak, attenuated by β(d) and P(NHI > d), plus the uniform share.
  const double peak = (1.0 - p.uniform_weight) * p.beta(2.0) / (std::sqrt(2.0 * M_PI) * p.range_sigma_m) *
                          std::exp(-p.false_positive_rate_per_m * 2.0) +
                      p.uniform_weight / p.max_range_m;
  EXPECT_NEAR(model.density(2.0, 2.0, 0.0), peak, 1e-12);
  EXPECT_GT(peak, 9.0);
  EXPECT_LT(model.density(2.0, 2.0, 0.5), 1.0);   // a 29° incidence gives no direct echo
  EXPECT_GT(model.max_range_mass(2.0, 0.5), model.max_range_mass(2.0, 0.0));
  // Readings shorter than the target are false positives (or the uniform share) either way.
  EXPECT_NEAR(model.density(0.5, 2.0, 0.0), model.density(0.5, 2.0, 0.5), 1e-3);
  // A target beyond the range: mostly the max-range reading.
  EXPECT_GT(model.likelihood(5.0, 6.0, 0.0), 0.7);
  EXPECT_EQ(model.density(5.0, 2.0, 0.0), 0.0);  // s = m is the mass, not the density
}

TEST(SonarModel, ItsSamplerMatchesItsDensity) {
  // 40,000 draws at each of six (d, φ) settings, on axis, blended and off
  // axis, binned in 25 cm (and the max-range reading on its own); Pearson's
  // χ² against the density's bin masses stays below the 1% critical value
  // for its degrees of freedom (bins with expected counts under 5 merged).
  // Then three more with a 15 cm minimum range: a wall inside it, on and
  // off axis, and one just beyond it.
  struct Setting {
    double d, phi_deg, min_range;
  };
  for (const auto& [d, phi_deg, min_range] :
       std::vector<Setting>{{1.0, 0.0, 0.0}, {2.5, 0.0, 0.0}, {4.0, 3.0, 0.0}, {2.0, 8.0, 0.0}, {1.5, 25.0, 0.0},
                            {3.0, 60.0, 0.0}, {0.1, 0.0, 0.15}, {0.1, 40.0, 0.15}, {0.2, 5.0, 0.15}}) {
    const SonarModel model(with_minimum_range(min_range));
    const double m = model.parameters().max_range_m;
    const double phi = phi_deg * M_PI / 180.0;
    RandomStream random(17, "sonar_sampler");
    const int n = 40000, bins = 20;
    std::vector<double> counts(bins + 1, 0.0), expected(bins + 1, 0.0);
    for (int i = 0; i < n; ++i) {
      const double s = model.sample(d, phi, random);
      counts[s >= m ? bins : std::min(bins - 1, static_cast<int>(s / (m / bins)))] += 1.0;
    }
    for (int b = 0; b < bins; ++b) {
      expected[b] = n * mass_between(model, d, phi, b * m / bins, (b + 1) * m / bins, 2000);
    }
    expected[bins] = n * model.max_range_mass(d, phi);
    const auto [chi2, dof] = driftlab::testing::pearson_chi_square(counts, expected);
    const int cells = dof + 1;
    const double critical = chi_square_quantile(0.99, dof);
    std::cout << "[ figure ] sonar sampler at d " << d << " m, phi " << phi_deg << " deg, min range " << min_range
              << " m: chi2 " << chi2 << " over "
              << cells - 1 << " dof (1% critical " << critical << ")\n";
    EXPECT_LT(chi2, critical) << "d " << d << ", phi " << phi_deg;
  }
}

TEST(SonarModel, RejectsParametersThatMakeNoDistribution) {
  SonarModelParameters p;
  p.range_sigma_m = 0.0;
  EXPECT_THROW(SonarModel{p}, std::invalid_argument);
  p = {};
  p.uniform_weight = 1.5;
  EXPECT_THROW(SonarModel{p}, std::invalid_argument);
  p = {};
  p.false_positive_rate_per_m = NAN;
  EXPECT_THROW(SonarModel{p}, std::invalid_argument);
  p = {};
  p.min_range_m = 5.0;  // not below the maximum range
  EXPECT_THROW(SonarModel{p}, std::invalid_argument);
  p.min_range_m = -0.1;
  EXPECT_THROW(SonarModel{p}, std::invalid_argument);
  p = {};
  p.range_sigma_m = 5.5;  // wider than the max range: no range reading
  EXPECT_THROW(SonarModel{p}, std::invalid_argument);
  p.range_sigma_m = 5.0;
  EXPECT_NO_THROW(SonarModel{p});
}

}  // namespace
}  // namespace driftlab
