// SPDX-License-Identifier: Apache-2.0
#include "estimators/inverse_cdf_table.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/statistics.h"

namespace driftlab {
namespace {

double worst_error_in_z(const NormalInverseCdfTable& table) {
  double worst = 0.0;
  for (int i = 0; i <= 99800; ++i) {
    const double p = 0.001 + 0.998 * i / 99800.0;
    worst = std::max(worst, std::abs(table.inverse(p) - normal_quantile(p)));
  }
  return worst;
}

TEST(NormalInverseCdfTable, WorstErrorInZOverTheCentralProbabilities) {
  // §3.5's table: 100 entries over z in [−5, 5], and a finer one.
  const double coarse = worst_error_in_z(NormalInverseCdfTable(100));
  const double fine = worst_error_in_z(NormalInverseCdfTable(1000));
  std::cout << "[ figure ] inverse-CDF table, worst |z error| for p in [0.001, 0.999]: 100 entries " << coarse
            << ", 1000 entries " << fine << "\n";
  EXPECT_LT(coarse, 0.01);
  EXPECT_LT(fine, 1e-4);
  EXPECT_LT(fine, coarse / 50.0);  // linear interpolation: error ∝ spacing²
}

TEST(NormalInverseCdfTable, ExactAtTheTableEntriesAndClampedBeyondThem) {
  const NormalInverseCdfTable table(101, 5.0);  // entries every 0.1 in z
  EXPECT_NEAR(table.inverse(normal_cdf(1.3)), 1.3, 1e-12);
  EXPECT_DOUBLE_EQ(table.inverse(0.0), -5.0);
  EXPECT_DOUBLE_EQ(table.inverse(1.0), 5.0);
}

TEST(NormalInverseCdfTable, SamplesPassAKolmogorovSmirnovTest) {
  // n = 20,000 draws from the 100-entry table: the KS statistic against Φ
  // stays below 1.628/√n (a 1% test) if the table's CDF error is small.
  const NormalInverseCdfTable table(100);
  RandomStream random(5, "ks_test");
  const int n = 20000;
  std::vector<double> z(n);
  for (double& v : z) v = table.sample(random, 0.0, 1.0);
  std::sort(z.begin(), z.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double f = normal_cdf(z[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  std::cout << "[ figure ] KS statistic of 20000 table samples: " << d << " (1% critical value "
            << 1.628 / std::sqrt(n) << ")\n";
  EXPECT_LT(d, 1.628 / std::sqrt(n));
}

}  // namespace
}  // namespace driftlab
