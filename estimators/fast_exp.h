// SPDX-License-Identifier: Apache-2.0
// e^x for the filter's inner loops, inline, for about two thirds of the
// libm call's cost: x = (64k + j)·ln2/64 + r with |r| ≤ ln2/128, and
// e^x = 2^k · 2^(j/64) · e^r, e^r by its Taylor series to r⁵ (the first
// term left out, r⁶/720, is below 4e-17). Within 3 ulp of std::exp over
// [−708, 709]; outside it (and for −∞ and NaN) std::exp answers, so
// subnormal results, 0 and +∞ are libm's.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace driftlab {

namespace fast_exp_detail {

inline std::array<double, 64> two_to_j_over_64() {
  std::array<double, 64> table{};
  for (int j = 0; j < 64; ++j) table[static_cast<std::size_t>(j)] = std::exp2(j / 64.0);
  return table;
}
// Initialized before main, so the inner loop reads it without a guard.
inline const std::array<double, 64> kTwoToJOver64 = two_to_j_over_64();

}  // namespace fast_exp_detail

inline double fast_exp(double x) {
  if (!(x >= -708.0 && x <= 709.0)) return std::exp(x);
  // n = round(x·64/ln2) by the 1.5·2^52 shift: the sum's low bits hold n.
  constexpr double kShift = 6755399441055744.0;
  const double shifted = x * 92.33248261689366 + kShift;
  std::uint64_t n_bits;
  std::memcpy(&n_bits, &shifted, sizeof n_bits);
  const double n = shifted - kShift;
  // Cody and Waite: ln2/64 in two parts, the first short enough that n times it is exact.
  const double r = (x - n * 0.010830424696905538) - n * -6.563929801064195e-13;
  const double r2 = r * r;
  const double e_r = (1.0 + r) + r2 * ((0.5 + r * (1.0 / 6.0)) + r2 * (1.0 / 24.0 + r * (1.0 / 120.0)));
  const double mantissa = fast_exp_detail::kTwoToJOver64[n_bits & 63u] * e_r;
  // 2^k, k = floor(n/64), by adding k to the exponent field (the result is normal here).
  std::uint64_t bits;
  std::memcpy(&bits, &mantissa, sizeof bits);
  bits += ((n_bits - 0x4338000000000000ull) >> 6) << 52;
  double out;
  std::memcpy(&out, &bits, sizeof out);
  return out;
}

}  // namespace driftlab
