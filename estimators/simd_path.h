// SPDX-License-Identifier: Apache-2.0
// Which vector instructions an inner loop may use on the processor it runs
// on, chosen at run time so that one build serves every x86-64 machine: the
// widest the processor and the system support, or the plain loop. Every
// path of a loop gives the same bits as the others (the same operations in
// the same order, lane by lane, with no fused multiply-add), so a path
// changes the speed of a run and never its results.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace driftlab {

enum class SimdPath {
  kScalar,  // one value at a time: any processor
  kAvx2,    // 4 doubles a vector, gathers (x86-64 AVX2)
  kAvx512,  // 8 doubles a vector, masked gathers (x86-64 AVX-512 F and VL)
};

// The environment variable that caps the widest path (scalar, avx2,
// avx512): to time a narrower one, or to see a run's result on it.
inline constexpr const char* kSimdCapVariable = "DRIFTLAB_SIMD";

const char* simd_path_name(SimdPath path);
std::optional<SimdPath> simd_path_named(const std::string& name);
// When DRIFTLAB_SIMD is set to no path's name, what is wrong, in one line
// (the command line and the Python module refuse it: a cap misspelt would
// go unnoticed); otherwise (unset, empty or a name) empty.
std::string simd_cap_error();
// `detected` (narrowest first) less the paths wider than `cap` names; all
// of them for no cap (nullptr or empty) or one that names no path.
std::vector<SimdPath> simd_paths_capped(std::vector<SimdPath> detected, const char* cap);
// The paths this processor can run, narrowest first (kScalar always), none
// wider than DRIFTLAB_SIMD names (an unknown name caps nothing: see simd_cap_error).
const std::vector<SimdPath>& simd_paths_available();
bool simd_path_available(SimdPath path);
// std::invalid_argument, "WHO: this processor has no PATH path", unless it has it.
void require_simd_path(SimdPath path, const char* who);
// The widest of them.
SimdPath best_simd_path();

}  // namespace driftlab
