// SPDX-License-Identifier: Apache-2.0
// The sonar sensor model of §5.4: p(s | d, φ), the probability of a reading s
// from a transducer whose nearest surface along the beam is at distance d and
// incidence φ, with a probability mass at the maximum range m (no echo).
//
// Built, as the notes describe, from competing Poisson processes, but written
// through the survival function S(s) = P(no return before s) so that every
// piece is non-negative and the density plus the max-range mass S(m) is one:
//  - on-axis (φ = 0, Eq 5-10): false positives at rate λF before d; the true
//    echo with probability β(d), normal around d. For s < d the false
//    positive's density carries the factor 1 − G(s) (no true echo yet), which
//    Eq 5-10's first line leaves out; for d ≤ s < m it is Eq 5-10's
//    β(d)·N(s)·P(NHI > d) exactly. G(s) = β(d)·∫₀ˢ N.
//  - off-axis (|φ| ≥ the reflection limit, Eq 5-11): false positives before d,
//    then a multi-reflection at rate λR counted from d: λR·e^{−λR(s−d)}·P(NHI > d)
//    (the notes write e^{−λR·s}, which would not integrate to the mass it leaves).
//  - in between, a linear blend by |φ|/limit (§5.4.3), and a uniform
//    no-information share mixed in against over-confidence (§5.4.3).
//  - a minimum range s_min (not in the notes; real transducers have one):
//    nothing is heard before it. False positives run from s_min, G(s) =
//    β(d)·∫ N from s_min to s, and a multi-reflection due before s_min is
//    lost; with s_min = 0 every formula above is unchanged.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "estimators/random_stream.h"

namespace driftlab {

struct SonarModelParameters {
  double max_range_m = 5.0;                  // m: the reading when no echo returns
  double range_sigma_m = 0.03;               // σ of the direct echo, at most max_range_m
  double false_positive_rate_per_m = 0.05;   // λF
  double multi_reflection_rate_per_m = 0.5;  // λR
  double beta_at_zero = 0.95;                // β(d) = clamp(β0 + β1·d, 0, 1): the direct
  double beta_slope_per_m = -0.05;           //   echo's chance of being detected
  double reflection_limit_rad = 0.2617993877991494;  // 15°: beyond it, no direct echo
  double uniform_weight = 0.05;              // share of the no-information model
  // The receiver is blanked while the transducer rings after its pulse:
  // nothing is heard before this range (a Polaroid 6500 ranges from about
  // 15 cm). Every return due earlier is lost; the uniform share covers
  // [min_range, m).
  double min_range_m = 0.0;

  // Empty when valid, else a message naming the first bad field.
  std::string validate() const;
  double beta(double d_m) const;
};

// Which part of the model produced a sampled reading.
enum class SonarReturnKind { kUniform, kFalsePositive, kDirect, kMultiReflection, kMaxRange };

class SonarModel {
 public:
  explicit SonarModel(const SonarModelParameters& parameters);

  // Density (1/m) of a reading s in [0, m); zero outside it.
  double density(double s_m, double d_m, double incidence_rad) const;
  // Probability of the max-range reading.
  double max_range_mass(double d_m, double incidence_rad) const;
  // What a filter multiplies in: the density for s < m, the mass for s ≥ m.
  double likelihood(double s_m, double d_m, double incidence_rad) const;
  // likelihood() on axis (φ = 0) and off axis (|φ| ≥ the limit) at once:
  // the ends that every φ's likelihood is the blend of (§5.4.3).
  void likelihood_ends(double s_m, double d_m, double* on_axis, double* off_axis) const;
  // The logs of likelihood_ends(), taken in log space: finite wherever the
  // model gives a chance, however small (a normal echo 40σ away, a false
  // positive rate of thousands per metre), where the linear form underflows
  // to 0; −∞ only where the model gives none.
  void log_likelihood_ends(double s_m, double d_m, double* log_on_axis, double* log_off_axis) const;
  // A reading drawn from the model by its generative story: the uniform
  // share, else the first of a false positive (Exp(λF), before d) and the
  // echo (direct: N(d, σ²) with probability β(d); multi-reflection: d +
  // Exp(λR)), the max range m when neither comes before m.
  double sample(double d_m, double incidence_rad, RandomStream& random, SonarReturnKind* kind = nullptr) const;
  const SonarModelParameters& parameters() const { return p_; }
  // How far the model is blended from on-axis (0) to off-axis (1) at incidence φ (§5.4.3).
  // Inline: a filter asks for it for every sample at every reading.
  double off_axis_share(double incidence_rad) const {
    return std::min(1.0, std::abs(incidence_rad) / p_.reflection_limit_rad);
  }

 private:
  double on_axis_density(double s, double d) const;
  double on_axis_survival(double s, double d) const;
  double off_axis_density(double s, double d) const;
  double no_false_positive(double s, double d) const;  // P(no false positive in [s_min, min(s, d)))
  double off_axis_survival(double s, double d) const;
  double echo_cdf(double s, double d) const;  // G(s)
  double log_no_false_positive(double s, double d) const;
  double log_on_axis_density(double s, double d) const;
  double log_off_axis_density(double s, double d) const;
  double log_on_axis_survival(double d) const;  // at the max range
  double log_off_axis_survival(double d) const;

  SonarModelParameters p_;
};

}  // namespace driftlab
