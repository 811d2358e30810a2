// SPDX-License-Identifier: Apache-2.0
// Seeded random numbers for one named component. Every stream derives from
// the scenario seed and the component's name, so adding a component never
// shifts another's draws, and the same seed gives bit-identical runs. The
// generators are specified bit for bit (mt19937_64, Marsaglia's polar method),
// unlike std::normal_distribution, whose output differs between libraries.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

namespace driftlab {

// A 64-bit seed for `component_name` under `scenario_seed` (FNV-1a, splitmix64).
std::uint64_t derive_seed(std::uint64_t scenario_seed, std::string_view component_name);

class RandomStream {
 public:
  RandomStream(std::uint64_t scenario_seed, std::string_view component_name);

  // Uniform in [0, 1), 53 random bits.
  double uniform01() {
    return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
  }
  // Normal with the given mean and standard deviation (≥ 0). Inline, as
  // uniform01(): the motion model and the roughening draw millions a run.
  double normal(double mean, double stddev) {
    if (has_spare_) {
      has_spare_ = false;
      return mean + stddev * spare_normal_;
    }
    // Marsaglia's polar method: two independent standard normals per accepted pair.
    double u, v, s;
    do {
      u = 2.0 * uniform01() - 1.0;
      v = 2.0 * uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    spare_normal_ = v * factor;
    has_spare_ = true;
    return mean + stddev * u * factor;
  }

  // A stream of its own for part `index` of this component's work (a block
  // of samples that a thread moves): it depends only on this stream's seed
  // and the index, not on what has been drawn from either, so parts can
  // draw in any order on any thread and give the same numbers.
  RandomStream derived(std::uint64_t index) const;

 private:
  explicit RandomStream(std::uint64_t seed) : seed_(seed), engine_(seed) {}
  std::uint64_t seed_;
  std::mt19937_64 engine_;
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace driftlab
