// SPDX-License-Identifier: Apache-2.0
// A covariance soak, shared by the Gaussian and the sampled pose's tests:
// many odometry steps of every kind, the covariance checked as it goes.
#pragma once

#include <algorithm>
#include <functional>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "estimators/random_stream.h"
#include "estimators/wheel_odometry.h"

namespace driftlab::testing {

struct CovarianceSoakResult {
  long checks = 0;
  double worst_ratio = 1.0;  // the smallest eigenvalue over the largest, at its worst
};

// Feeds `updates` steps to `step` in runs of 1 to 200 of one kind (straight
// both ways, turns in place both ways, zero-length steps, arcs, drawn from
// `random`), and every 1000th step checks `covariance()`: finite, exactly
// symmetric, its smallest eigenvalue at least −1e-12 of its largest. Records
// a test failure and stops at the first that is not.
inline CovarianceSoakResult soak_covariance(long updates, RandomStream random,
                                            const std::function<void(const OdometryIncrement&, long)>& step,
                                            const std::function<Eigen::Matrix3d()>& covariance) {
  const OdometryIncrement kinds[] = {{0.004, 0.0, 0.0}, {-0.004, 0.0, 0.0}, {0.0, 0.01, 0.0},
                                     {0.0, -0.01, 0.0}, {0.0, 0.0, 0.0},    {0.003, 0.002, 0.0}};
  CovarianceSoakResult result;
  for (long n = 0; n < updates;) {
    const OdometryIncrement& kind = kinds[static_cast<int>(random.uniform01() * 6.0)];
    const long run = 1 + static_cast<long>(random.uniform01() * 200.0);
    for (long k = 0; k < run && n < updates; ++k, ++n) {
      step(kind, n);
      if (n % 1000 != 999) continue;
      const Eigen::Matrix3d C = covariance();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(C);
      const double smallest = eigen.eigenvalues()(0), largest = eigen.eigenvalues()(2);
      const bool good = C.allFinite() && C == C.transpose() && largest > 0.0 && smallest >= -1e-12 * largest;
      EXPECT_TRUE(good) << "step " << n << "\n" << C;
      if (!good) return result;
      result.worst_ratio = std::min(result.worst_ratio, smallest / largest);
      ++result.checks;
    }
  }
  return result;
}

}  // namespace driftlab::testing
