// SPDX-License-Identifier: Apache-2.0
// Seeded random numbers for one named component. Every stream derives from
// the scenario seed and the component's name, so adding a component never
// shifts another's draws, and the same seed gives bit-identical runs. The
// generators are specified bit for bit (mt19937_64, Marsaglia's polar method),
// unlike std::normal_distribution, whose output differs between libraries.
#pragma once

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
  double uniform01();
  // Normal with the given mean and standard deviation (≥ 0).
  double normal(double mean, double stddev);

 private:
  std::mt19937_64 engine_;
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace driftlab
