#include "estimators/sonar_model.h"
#include "estimators/statistics.h"
#include "test_support.h"

#include <cmath>
#include <iostream>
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

// ∫₀^m density ds, split at d, where the density jumps (off axis) or bends.
double integral(const SonarModel& model, double d, double phi) {
  const double m = model.parameters().max_range_m;
  if (d >= m) return simpson(model, d, phi, 0.0, m, 200000);
  return simpson(model, d, phi, 0.0, d, 100000) + simpson(model, d, phi, d, m, 100000);
}

TEST(SonarModel, DensityPlusMaxRangeMassIsOneAndNeverNegative) {
  const SonarModel model(SonarModelParameters{});
  double worst = 0.0;
  for (const double d : {0.2, 0.8, 2.0, 3.7, 4.95, 7.0}) {
    for (const double phi_deg : {0.0, 5.0, 10.0, 15.0, 40.0, -60.0}) {
      const double phi = phi_deg * M_PI / 180.0;
      const double total = integral(model, d, phi) + model.max_range_mass(d, phi);
      worst = std::max(worst, std::abs(total - 1.0));
      EXPECT_NEAR(total, 1.0, 1e-6) << "d " << d << ", phi " << phi_deg;
      EXPECT_GE(model.max_range_mass(d, phi), 0.0);
      for (double s = 0.0; s < 5.0; s += 0.01) ASSERT_GE(model.density(s, d, phi), 0.0) << s;
    }
  }
  std::cout << "[ figure ] sonar model: worst |∫p + P(max) − 1| over 36 (d, φ) settings " << worst << "\n";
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
  const SonarModel model(SonarModelParameters{});
  const double m = model.parameters().max_range_m;
  for (const auto& [d, phi_deg] : std::vector<std::pair<double, double>>{{1.0, 0.0}, {2.5, 0.0}, {4.0, 3.0},
                                                                       {2.0, 8.0}, {1.5, 25.0}, {3.0, 60.0}}) {
    const double phi = phi_deg * M_PI / 180.0;
    RandomStream random(17, "sonar_sampler");
    const int n = 40000, bins = 20;
    std::vector<double> counts(bins + 1, 0.0), expected(bins + 1, 0.0);
    for (int i = 0; i < n; ++i) {
      const double s = model.sample(d, phi, random);
      counts[s >= m ? bins : std::min(bins - 1, static_cast<int>(s / (m / bins)))] += 1.0;
    }
    for (int b = 0; b < bins; ++b) {
      // The bin's mass, split at d where the density may jump.
      const double lo = b * m / bins, hi = (b + 1) * m / bins;
      double mass = 0.0;
      for (const auto& [a, z] : {std::pair<double, double>{lo, std::min(hi, std::max(lo, d))},
                                 std::pair<double, double>{std::max(lo, std::min(hi, d)), hi}}) {
        if (z > a) mass += simpson(model, d, phi, a, z, 2000);
      }
      expected[b] = n * mass;
    }
    expected[bins] = n * model.max_range_mass(d, phi);
    const auto [chi2, dof] = driftlab::testing::pearson_chi_square(counts, expected);
    const int cells = dof + 1;
    const double critical = chi_square_quantile(0.99, dof);
    std::cout << "[ figure ] sonar sampler at d " << d << " m, phi " << phi_deg << " deg: chi2 " << chi2 << " over "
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
}

}  // namespace
}  // namespace driftlab
