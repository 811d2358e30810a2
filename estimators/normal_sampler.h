// SPDX-License-Identifier: Apache-2.0
// Where the sampled pose and the filter get their normal draws: Marsaglia's
// polar method (RandomStream::normal, exact to double precision, with
// tails of any length), or the notes' table-driven inverse CDF (§3.5: 100
// entries of Φ over z in [−5, 5], bisection and linear interpolation),
// which costs one uniform a draw and never goes beyond ±5σ. The polar
// method is the default: it is exact, and on the machines measured it is
// also the faster (`driftlab bench` gives both, with each one's error).
#pragma once

#include "estimators/inverse_cdf_table.h"
#include "estimators/random_stream.h"

namespace driftlab {

enum class NormalSamplerKind { kPolar, kTable };

class NormalSampler {
 public:
  explicit NormalSampler(NormalSamplerKind kind = NormalSamplerKind::kPolar) : kind_(kind) {}
  double operator()(RandomStream& random, double mean, double stddev) const {
    return kind_ == NormalSamplerKind::kTable ? table().sample(random, mean, stddev) : random.normal(mean, stddev);
  }
  NormalSamplerKind kind() const { return kind_; }
  // The notes' table, shared by every sampler that uses it.
  static const NormalInverseCdfTable& table() {
    static const NormalInverseCdfTable shared(100, 5.0);
    return shared;
  }

 private:
  NormalSamplerKind kind_;
};

}  // namespace driftlab
