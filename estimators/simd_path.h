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

const char* simd_path_name(SimdPath path);
std::optional<SimdPath> simd_path_named(const std::string& name);
// The paths this processor can run, narrowest first (kScalar always).
const std::vector<SimdPath>& simd_paths_available();
bool simd_path_available(SimdPath path);
// The widest of them.
SimdPath best_simd_path();

}  // namespace driftlab
