// SPDX-License-Identifier: Apache-2.0
#include "estimators/random_stream.h"

#include <cmath>

namespace driftlab {

namespace {
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
}  // namespace

std::uint64_t derive_seed(std::uint64_t scenario_seed, std::string_view component_name) {
  std::uint64_t hash = 0xCBF29CE484222325ULL;  // FNV-1a offset basis
  for (const char c : component_name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001B3ULL;
  }
  return splitmix64(splitmix64(scenario_seed) ^ hash);
}

RandomStream::RandomStream(std::uint64_t scenario_seed, std::string_view component_name)
    : RandomStream(derive_seed(scenario_seed, component_name)) {}

RandomStream RandomStream::derived(std::uint64_t index) const {
  return RandomStream(splitmix64(seed_ ^ splitmix64(index)));
}

}  // namespace driftlab
