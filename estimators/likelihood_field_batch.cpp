// SPDX-License-Identifier: Apache-2.0
#include "estimators/likelihood_field_batch.h"

#include "estimators/x86_intrinsics.h"

namespace driftlab {

namespace {

using Lookup = LikelihoodField::Lookup;

// One pose's sum, the plain loop every path must equal.
double sum_at(const Lookup& field, const BeamEndpoints& beams, double x, double y, double c, double s) {
  double sum = 0.0;
  for (std::size_t b = 0; b < beams.count; ++b) {
    const double u = beams.u_m[b], v = beams.v_m[b];
    sum += field.log_likelihood(x + c * u - s * v, y + s * u + c * v);
  }
  return sum;
}

void sum_scalar(const Lookup& field, const BeamEndpoints& beams, const ScannerPoses& poses, std::size_t first,
                double* sums) {
  for (std::size_t i = first; i < poses.count; ++i) {
    sums[i] = sum_at(field, beams, poses.x_m[i], poses.y_m[i], poses.cos_theta[i], poses.sin_theta[i]);
  }
}

#ifdef DRIFTLAB_X86_PATHS
// The vector paths below follow Lookup::log_likelihood step by step: the
// endpoint ((x + c·u) − s·v, (y + s·u) + c·v), the cell coordinates, the
// bounds test (false for NaN, as the plain test), truncation to the cell,
// the row differences in float, the bilinear blend in double, the peak
// less its square. A lane outside the field reads nothing and gets the far
// value.

__attribute__((target("avx2"))) void sum_avx2(const Lookup& field, const BeamEndpoints& beams,
                                              const ScannerPoses& poses, double* sums) {
  constexpr std::size_t kLanes = 4;
  const __m256d inverse_cell = _mm256_set1_pd(field.inverse_cell_m);
  const __m256d centre_x = _mm256_set1_pd(field.centre_x), centre_y = _mm256_set1_pd(field.centre_y);
  const __m256d last_x = _mm256_set1_pd(field.last_x), last_y = _mm256_set1_pd(field.last_y);
  const __m256d far = _mm256_set1_pd(field.far_log_likelihood), zero = _mm256_setzero_pd();
  const __m256d peak = _mm256_set1_pd(field.peak_log_likelihood);
  const __m128i columns = _mm_set1_epi32(field.columns), one = _mm_set1_epi32(1);
  // The low 32 bits of each 64-bit lane: a double's mask as an int's.
  const __m256i low_halves = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
  std::size_t i = 0;
  for (; i + kLanes <= poses.count; i += kLanes) {
    const __m256d x = _mm256_loadu_pd(poses.x_m + i), y = _mm256_loadu_pd(poses.y_m + i);
    const __m256d c = _mm256_loadu_pd(poses.cos_theta + i), s = _mm256_loadu_pd(poses.sin_theta + i);
    __m256d sum = zero;
    for (std::size_t b = 0; b < beams.count; ++b) {
      const __m256d u = _mm256_set1_pd(beams.u_m[b]), v = _mm256_set1_pd(beams.v_m[b]);
      const __m256d end_x = _mm256_sub_pd(_mm256_add_pd(x, _mm256_mul_pd(c, u)), _mm256_mul_pd(s, v));
      const __m256d end_y = _mm256_add_pd(_mm256_add_pd(y, _mm256_mul_pd(s, u)), _mm256_mul_pd(c, v));
      const __m256d fx = _mm256_sub_pd(_mm256_mul_pd(end_x, inverse_cell), centre_x);
      const __m256d fy = _mm256_sub_pd(_mm256_mul_pd(end_y, inverse_cell), centre_y);
      const __m256d inside = _mm256_and_pd(
          _mm256_and_pd(_mm256_cmp_pd(fx, zero, _CMP_GE_OQ), _mm256_cmp_pd(fy, zero, _CMP_GE_OQ)),
          _mm256_and_pd(_mm256_cmp_pd(fx, last_x, _CMP_LT_OQ), _mm256_cmp_pd(fy, last_y, _CMP_LT_OQ)));
      const __m128i inside32 =
          _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(inside), low_halves));
      // Outside lanes truncate to anything: their cells are masked to 0.
      const __m128i cell_x = _mm_and_si128(_mm256_cvttpd_epi32(fx), inside32);
      const __m128i cell_y = _mm_and_si128(_mm256_cvttpd_epi32(fy), inside32);
      const __m256d tx = _mm256_sub_pd(fx, _mm256_cvtepi32_pd(cell_x));
      const __m256d ty = _mm256_sub_pd(fy, _mm256_cvtepi32_pd(cell_y));
      const __m128i at = _mm_add_epi32(_mm_mullo_epi32(cell_y, columns), cell_x);
      const __m128i above_at = _mm_add_epi32(at, columns);
      const __m128 mask = _mm_castsi128_ps(inside32), none = _mm_setzero_ps();
      const __m128 r0 = _mm_mask_i32gather_ps(none, field.table, at, mask, 4);
      const __m128 r1 = _mm_mask_i32gather_ps(none, field.table, _mm_add_epi32(at, one), mask, 4);
      const __m128 n0 = _mm_mask_i32gather_ps(none, field.table, above_at, mask, 4);
      const __m128 n1 = _mm_mask_i32gather_ps(none, field.table, _mm_add_epi32(above_at, one), mask, 4);
      const __m256d below = _mm256_add_pd(_mm256_cvtps_pd(r0), _mm256_mul_pd(tx, _mm256_cvtps_pd(_mm_sub_ps(r1, r0))));
      const __m256d above = _mm256_add_pd(_mm256_cvtps_pd(n0), _mm256_mul_pd(tx, _mm256_cvtps_pd(_mm_sub_ps(n1, n0))));
      const __m256d root = _mm256_add_pd(below, _mm256_mul_pd(ty, _mm256_sub_pd(above, below)));
      const __m256d l = _mm256_sub_pd(peak, _mm256_mul_pd(root, root));
      sum = _mm256_add_pd(sum, _mm256_blendv_pd(far, l, inside));
    }
    _mm256_storeu_pd(sums + i, sum);
  }
  sum_scalar(field, beams, poses, i, sums);
}

__attribute__((target("avx2,avx512f,avx512vl"))) void sum_avx512(const Lookup& field, const BeamEndpoints& beams,
                                                                 const ScannerPoses& poses, double* sums) {
  constexpr std::size_t kLanes = 8;
  const __m512d inverse_cell = _mm512_set1_pd(field.inverse_cell_m);
  const __m512d centre_x = _mm512_set1_pd(field.centre_x), centre_y = _mm512_set1_pd(field.centre_y);
  const __m512d last_x = _mm512_set1_pd(field.last_x), last_y = _mm512_set1_pd(field.last_y);
  const __m512d far = _mm512_set1_pd(field.far_log_likelihood), zero = _mm512_setzero_pd();
  const __m512d peak = _mm512_set1_pd(field.peak_log_likelihood);
  const __m256i columns = _mm256_set1_epi32(field.columns);
  std::size_t i = 0;
  for (; i + kLanes <= poses.count; i += kLanes) {
    const __m512d x = _mm512_loadu_pd(poses.x_m + i), y = _mm512_loadu_pd(poses.y_m + i);
    const __m512d c = _mm512_loadu_pd(poses.cos_theta + i), s = _mm512_loadu_pd(poses.sin_theta + i);
    __m512d sum = zero;
    for (std::size_t b = 0; b < beams.count; ++b) {
      const __m512d u = _mm512_set1_pd(beams.u_m[b]), v = _mm512_set1_pd(beams.v_m[b]);
      const __m512d end_x = _mm512_sub_pd(_mm512_add_pd(x, _mm512_mul_pd(c, u)), _mm512_mul_pd(s, v));
      const __m512d end_y = _mm512_add_pd(_mm512_add_pd(y, _mm512_mul_pd(s, u)), _mm512_mul_pd(c, v));
      const __m512d fx = _mm512_sub_pd(_mm512_mul_pd(end_x, inverse_cell), centre_x);
      const __m512d fy = _mm512_sub_pd(_mm512_mul_pd(end_y, inverse_cell), centre_y);
      __mmask8 inside = _mm512_cmp_pd_mask(fx, zero, _CMP_GE_OQ);
      inside = _mm512_mask_cmp_pd_mask(inside, fy, zero, _CMP_GE_OQ);
      inside = _mm512_mask_cmp_pd_mask(inside, fx, last_x, _CMP_LT_OQ);
      inside = _mm512_mask_cmp_pd_mask(inside, fy, last_y, _CMP_LT_OQ);
      const __m256i cell_x = _mm512_maskz_cvttpd_epi32(inside, fx), cell_y = _mm512_maskz_cvttpd_epi32(inside, fy);
      const __m512d tx = _mm512_sub_pd(fx, _mm512_cvtepi32_pd(cell_x));
      const __m512d ty = _mm512_sub_pd(fy, _mm512_cvtepi32_pd(cell_y));
      const __m256i at = _mm256_add_epi32(_mm256_mullo_epi32(cell_y, columns), cell_x);
      const __m256i above_at = _mm256_add_epi32(at, columns);
      // A cell and its right-hand neighbour are one 8-byte read: two gathers, not four.
      const __m512i none = _mm512_setzero_si512();
      const __m512i row_pairs = _mm512_mask_i32gather_epi64(none, inside, at, field.table, 4);
      const __m512i next_pairs = _mm512_mask_i32gather_epi64(none, inside, above_at, field.table, 4);
      const __m256 r0 = _mm256_castsi256_ps(_mm512_cvtepi64_epi32(row_pairs));
      const __m256 r1 = _mm256_castsi256_ps(_mm512_cvtepi64_epi32(_mm512_srli_epi64(row_pairs, 32)));
      const __m256 n0 = _mm256_castsi256_ps(_mm512_cvtepi64_epi32(next_pairs));
      const __m256 n1 = _mm256_castsi256_ps(_mm512_cvtepi64_epi32(_mm512_srli_epi64(next_pairs, 32)));
      const __m512d below = _mm512_add_pd(_mm512_cvtps_pd(r0), _mm512_mul_pd(tx, _mm512_cvtps_pd(_mm256_sub_ps(r1, r0))));
      const __m512d above = _mm512_add_pd(_mm512_cvtps_pd(n0), _mm512_mul_pd(tx, _mm512_cvtps_pd(_mm256_sub_ps(n1, n0))));
      const __m512d root = _mm512_add_pd(below, _mm512_mul_pd(ty, _mm512_sub_pd(above, below)));
      const __m512d l = _mm512_sub_pd(peak, _mm512_mul_pd(root, root));
      sum = _mm512_add_pd(sum, _mm512_mask_blend_pd(inside, far, l));
    }
    _mm512_storeu_pd(sums + i, sum);
  }
  sum_scalar(field, beams, poses, i, sums);
}
#endif

}  // namespace

void sum_field_log_likelihoods(const Lookup& field, const BeamEndpoints& beams, const ScannerPoses& poses, double* sums,
                               SimdPath path) {
  require_simd_path(path, "likelihood field");
  switch (path) {
#ifdef DRIFTLAB_X86_PATHS
    case SimdPath::kAvx512: return sum_avx512(field, beams, poses, sums);
    case SimdPath::kAvx2: return sum_avx2(field, beams, poses, sums);
#endif
    default: return sum_scalar(field, beams, poses, 0, sums);
  }
}

}  // namespace driftlab
