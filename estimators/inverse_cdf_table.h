// SPDX-License-Identifier: Apache-2.0
// Picking from a distribution by its cumulative table (§3.5): a table of the
// standard normal CDF at evenly spaced z over [−z_limit, z_limit], searched by
// bisection for the two entries that bracket a probability a, and linear
// interpolation between them. Deterministic and fast; its error against the
// exact inverse (normal_quantile) is measured in the tests and the bench.
#pragma once

#include <cstddef>
#include <vector>

#include "estimators/random_stream.h"

namespace driftlab {

class NormalInverseCdfTable {
 public:
  // At least two entries; the notes suggest 100 over z in [−5, 5].
  explicit NormalInverseCdfTable(std::size_t entries = 100, double z_limit = 5.0);

  // z with Φ(z) ≈ a, for a in [0, 1]; clamped to ±z_limit beyond the table.
  double inverse(double a) const;
  // σ·z + μ (Eq 3-11) with z = inverse(uniform).
  double sample(RandomStream& random, double mean, double stddev) const {
    return mean + stddev * inverse(random.uniform01());
  }
  std::size_t entries() const { return z_.size(); }

 private:
  std::vector<double> z_;
  std::vector<double> p_;
};

}  // namespace driftlab
