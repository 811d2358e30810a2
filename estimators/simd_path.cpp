// SPDX-License-Identifier: Apache-2.0
#include "estimators/simd_path.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace driftlab {

namespace {
std::vector<SimdPath> detect() {
  std::vector<SimdPath> paths{SimdPath::kScalar};
#if defined(__x86_64__) && defined(__GNUC__)
  // libgcc's answers count the system's support too (XGETBV): a processor
  // whose registers the kernel does not save reports none.
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) paths.push_back(SimdPath::kAvx2);
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")) paths.push_back(SimdPath::kAvx512);
#endif
  return simd_paths_capped(paths, std::getenv(kSimdCapVariable));
}
}  // namespace

const char* simd_path_name(SimdPath path) {
  switch (path) {
    case SimdPath::kAvx2: return "avx2";
    case SimdPath::kAvx512: return "avx512";
    case SimdPath::kScalar: break;
  }
  return "scalar";
}

std::optional<SimdPath> simd_path_named(const std::string& name) {
  for (const SimdPath path : {SimdPath::kScalar, SimdPath::kAvx2, SimdPath::kAvx512}) {
    if (name == simd_path_name(path)) return path;
  }
  return std::nullopt;
}

std::vector<SimdPath> simd_paths_capped(std::vector<SimdPath> detected, const char* cap) {
  if (cap == nullptr) return detected;
  if (const std::optional<SimdPath> widest = simd_path_named(cap)) {
    while (detected.size() > 1 && detected.back() > *widest) detected.pop_back();
  }
  return detected;
}

std::string simd_cap_error() {
  const char* cap = std::getenv(kSimdCapVariable);
  if (cap == nullptr || *cap == '\0' || simd_path_named(cap)) return "";  // set empty: unset
  return std::string(kSimdCapVariable) + "='" + cap + "': not a vector path (scalar, avx2 or avx512)";
}

const std::vector<SimdPath>& simd_paths_available() {
  static const std::vector<SimdPath> paths = detect();
  return paths;
}

bool simd_path_available(SimdPath path) {
  const std::vector<SimdPath>& paths = simd_paths_available();
  return std::find(paths.begin(), paths.end(), path) != paths.end();
}

void require_simd_path(SimdPath path, const char* who) {
  if (!simd_path_available(path)) {
    throw std::invalid_argument(std::string(who) + ": this processor has no " + simd_path_name(path) + " path");
  }
}

SimdPath best_simd_path() { return simd_paths_available().back(); }

}  // namespace driftlab
