// SPDX-License-Identifier: Apache-2.0
#include "estimators/scanner_poses.h"

#include "estimators/sine_table.h"
#include "estimators/x86_intrinsics.h"

namespace driftlab {

namespace {

static_assert(sizeof(Pose2) == 3 * sizeof(double), "the vector paths read a sample as three doubles");

void poses_scalar(const Pose2* samples, const std::uint32_t* chosen, std::size_t first, std::size_t count,
                  const Pose2& X, const ScannerPoseArrays& out) {
  const SineTable& trig = SineTable::instance();
  for (std::size_t k = first; k < count; ++k) {
    const Pose2& p = samples[chosen[k]];
    double c, s;
    trig.sincos(p.theta_rad, &c, &s);
    out.x_m[k] = p.x_m + c * X.x_m - s * X.y_m;
    out.y_m[k] = p.y_m + s * X.x_m + c * X.y_m;
    trig.sincos(p.theta_rad + X.theta_rad, &out.cos_theta[k], &out.sin_theta[k]);
  }
}

#ifdef DRIFTLAB_X86_PATHS
// SineTable::sincos, step by step (its constants are the table's).
struct TableConstants {
  double steps_per_rad = SineTable::kSteps / (2.0 * M_PI), rad_per_step = 2.0 * M_PI / SineTable::kSteps;
  double shift = 6755399441055744.0;  // 1.5·2^52: adding it rounds to a whole step
  const double* cos = SineTable::instance().cos_entries();
  const double* sin = SineTable::instance().sin_entries();
};

__attribute__((target("avx2"))) void sincos_avx2(const TableConstants& t, __m256d angle, __m256d* c, __m256d* s) {
  const __m256d steps = _mm256_mul_pd(angle, _mm256_set1_pd(t.steps_per_rad));
  const __m256d shifted = _mm256_add_pd(steps, _mm256_set1_pd(t.shift));
  const __m256d nearest = _mm256_sub_pd(shifted, _mm256_set1_pd(t.shift));
  const __m256i entry = _mm256_and_si256(_mm256_castpd_si256(shifted), _mm256_set1_epi64x(SineTable::kSteps - 1));
  const __m256d delta = _mm256_mul_pd(_mm256_sub_pd(steps, nearest), _mm256_set1_pd(t.rad_per_step));
  const __m256d delta2 = _mm256_mul_pd(delta, delta);
  const __m256d cos_delta = _mm256_sub_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(_mm256_set1_pd(0.5), delta2));
  const __m256d sin_delta =
      _mm256_mul_pd(delta, _mm256_sub_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(delta2, _mm256_set1_pd(1.0 / 6.0))));
  const __m256d cos_entry = _mm256_i64gather_pd(t.cos, entry, 8), sin_entry = _mm256_i64gather_pd(t.sin, entry, 8);
  *c = _mm256_sub_pd(_mm256_mul_pd(cos_entry, cos_delta), _mm256_mul_pd(sin_entry, sin_delta));
  *s = _mm256_add_pd(_mm256_mul_pd(sin_entry, cos_delta), _mm256_mul_pd(cos_entry, sin_delta));
}

__attribute__((target("avx2"))) void poses_avx2(const Pose2* samples, const std::uint32_t* chosen, std::size_t count,
                                                const Pose2& X, const ScannerPoseArrays& out) {
  constexpr std::size_t kLanes = 4;
  const TableConstants table;
  const auto* base = reinterpret_cast<const double*>(samples);
  const __m256d Xx = _mm256_set1_pd(X.x_m), Xy = _mm256_set1_pd(X.y_m), Xtheta = _mm256_set1_pd(X.theta_rad);
  std::size_t k = 0;
  for (; k + kLanes <= count; k += kLanes) {
    // Each sample's three doubles start at 3·its index.
    const __m128i at = _mm_loadu_si128(reinterpret_cast<const __m128i*>(chosen + k));
    const __m128i x_at = _mm_add_epi32(_mm_add_epi32(at, at), at);
    const __m256d x = _mm256_i32gather_pd(base, x_at, 8);
    const __m256d y = _mm256_i32gather_pd(base + 1, x_at, 8), theta = _mm256_i32gather_pd(base + 2, x_at, 8);
    __m256d c, s, lc, ls;
    sincos_avx2(table, theta, &c, &s);
    _mm256_storeu_pd(out.x_m + k, _mm256_sub_pd(_mm256_add_pd(x, _mm256_mul_pd(c, Xx)), _mm256_mul_pd(s, Xy)));
    _mm256_storeu_pd(out.y_m + k, _mm256_add_pd(_mm256_add_pd(y, _mm256_mul_pd(s, Xx)), _mm256_mul_pd(c, Xy)));
    sincos_avx2(table, _mm256_add_pd(theta, Xtheta), &lc, &ls);
    _mm256_storeu_pd(out.cos_theta + k, lc);
    _mm256_storeu_pd(out.sin_theta + k, ls);
  }
  poses_scalar(samples, chosen, k, count, X, out);
}

__attribute__((target("avx2,avx512f,avx512vl"))) void sincos_avx512(const TableConstants& t, __m512d angle, __m512d* c,
                                                                    __m512d* s) {
  const __m512d steps = _mm512_mul_pd(angle, _mm512_set1_pd(t.steps_per_rad));
  const __m512d shifted = _mm512_add_pd(steps, _mm512_set1_pd(t.shift));
  const __m512d nearest = _mm512_sub_pd(shifted, _mm512_set1_pd(t.shift));
  const __m512i entry = _mm512_and_si512(_mm512_castpd_si512(shifted), _mm512_set1_epi64(SineTable::kSteps - 1));
  const __m512d delta = _mm512_mul_pd(_mm512_sub_pd(steps, nearest), _mm512_set1_pd(t.rad_per_step));
  const __m512d delta2 = _mm512_mul_pd(delta, delta);
  const __m512d cos_delta = _mm512_sub_pd(_mm512_set1_pd(1.0), _mm512_mul_pd(_mm512_set1_pd(0.5), delta2));
  const __m512d sin_delta =
      _mm512_mul_pd(delta, _mm512_sub_pd(_mm512_set1_pd(1.0), _mm512_mul_pd(delta2, _mm512_set1_pd(1.0 / 6.0))));
  const __m512d cos_entry = _mm512_i64gather_pd(entry, t.cos, 8), sin_entry = _mm512_i64gather_pd(entry, t.sin, 8);
  *c = _mm512_sub_pd(_mm512_mul_pd(cos_entry, cos_delta), _mm512_mul_pd(sin_entry, sin_delta));
  *s = _mm512_add_pd(_mm512_mul_pd(sin_entry, cos_delta), _mm512_mul_pd(cos_entry, sin_delta));
}

__attribute__((target("avx2,avx512f,avx512vl"))) void poses_avx512(const Pose2* samples, const std::uint32_t* chosen,
                                                                   std::size_t count, const Pose2& X,
                                                                   const ScannerPoseArrays& out) {
  constexpr std::size_t kLanes = 8;
  const TableConstants table;
  const auto* base = reinterpret_cast<const double*>(samples);
  const __m512d Xx = _mm512_set1_pd(X.x_m), Xy = _mm512_set1_pd(X.y_m), Xtheta = _mm512_set1_pd(X.theta_rad);
  std::size_t k = 0;
  for (; k + kLanes <= count; k += kLanes) {
    const __m256i at = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(chosen + k));
    const __m256i x_at = _mm256_add_epi32(_mm256_add_epi32(at, at), at);
    const __m512d x = _mm512_i32gather_pd(x_at, base, 8);
    const __m512d y = _mm512_i32gather_pd(x_at, base + 1, 8), theta = _mm512_i32gather_pd(x_at, base + 2, 8);
    __m512d c, s, lc, ls;
    sincos_avx512(table, theta, &c, &s);
    _mm512_storeu_pd(out.x_m + k, _mm512_sub_pd(_mm512_add_pd(x, _mm512_mul_pd(c, Xx)), _mm512_mul_pd(s, Xy)));
    _mm512_storeu_pd(out.y_m + k, _mm512_add_pd(_mm512_add_pd(y, _mm512_mul_pd(s, Xx)), _mm512_mul_pd(c, Xy)));
    sincos_avx512(table, _mm512_add_pd(theta, Xtheta), &lc, &ls);
    _mm512_storeu_pd(out.cos_theta + k, lc);
    _mm512_storeu_pd(out.sin_theta + k, ls);
  }
  poses_scalar(samples, chosen, k, count, X, out);
}
#endif

}  // namespace

void scanner_poses_of(const Pose2* samples, const std::uint32_t* chosen, std::size_t count, const Pose2& X_sample_scanner,
                      const ScannerPoseArrays& out, SimdPath path) {
  require_simd_path(path, "scanner poses");
  switch (path) {
#ifdef DRIFTLAB_X86_PATHS
    case SimdPath::kAvx512: return poses_avx512(samples, chosen, count, X_sample_scanner, out);
    case SimdPath::kAvx2: return poses_avx2(samples, chosen, count, X_sample_scanner, out);
#endif
    default: return poses_scalar(samples, chosen, 0, count, X_sample_scanner, out);
  }
}

}  // namespace driftlab
