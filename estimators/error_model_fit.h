// SPDX-License-Identifier: Apache-2.0
// Maximum-likelihood fit of the odometry error model (§1.4, Eq 1-8) to a log
// with ground truth. The log is cut into windows; in each, odometry's motion
// is compared with the truth's, and the errors are taken as independent
// zero-mean normals with the model's variances:
//   distance error  e_s = d_true − c_s·d_odo             var = kR·s
//   heading error   e_θ = θ_true − (c_θ·θ_odo + δ·S)     var = kθ·a + kD·s
// with s and a the distance travelled and the amount turned by odometry in
// the window, S the signed travel, d the signed chord of the window's motion,
// and c_s, c_θ, δ the systematic correction (§1.4.6), fitted too when asked
// (else 1, 1, 0). The estimators apply the model to corrected motion (the
// drift per corrected metre, the variances per corrected metre and radian),
// so the fit uses c_s·s, c_s·S and |c_θ|·a (the last up to the drift's δ·s,
// which sums of a window cannot separate). A chord's error mixes in turn
// errors when the window turns, so kR uses only windows that turn less than a bound.
//
// What a window needs: for kR at least min_travel_m (2 cm) of travel and at
// most max_turn_for_range_rad (0.1 rad) of turning; for kθ and kD at least
// 1 mm of travel or 1 mrad of turning. kθ is told from kD only when some
// windows turn in place and others drive straight (their columns a and s
// not proportional); and the heading's variances only when the truth's
// heading is measured apart from the odometry: one that follows the
// odometry's (a data set that derives it from the odometry) leaves residuals
// of rounding size, and the fit then refuses kθ and kD and says why.
//
// Robust fit (robust = true): 3σ trimming. Windows whose normalized residual
// lies beyond ±3 under the current fit are left out and the variances are
// fitted again on the rest, divided by 0.9733 (a normal's variance truncated
// at ±3σ), until the windows kept settle; heavy-tailed residuals (a lost
// stretch, a bad truth sample) then no longer set the variances.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "estimators/odometry_error_model.h"

namespace driftlab {

struct MotionWindow {
  double start_t_s = 0.0;        // the window's odometry stamps (windows come in time order)
  double end_t_s = 0.0;
  double travelled_m = 0.0;      // s = Σ|Δs| of odometry
  double turned_rad = 0.0;       // a = Σ|Δθ|
  double signed_travel_m = 0.0;  // S = ΣΔs
  double odometry_distance_m = 0.0;  // d_odo: the signed chord (negative backwards)
  double odometry_turn_rad = 0.0;    // θ_odo: net Δθ
  double true_distance_m = 0.0;      // d_true, signed along the odometry's direction
  double true_turn_rad = 0.0;        // θ_true
};

// A fitted value with its 95% interval (a variance's clipped at 0). NaN
// when it could not be identified.
struct FittedParameter {
  double value = 0.0;
  double low = 0.0;
  double high = 0.0;
};

// How the normalized residuals z = e/σ of the windows spread: for a model
// that holds, unit standard deviation, excess kurtosis 0, and 4.55% beyond
// ±2, 0.27% beyond ±3.
struct ResidualSpread {
  std::size_t windows = 0;
  double std_dev = 0.0;
  double excess_kurtosis = 0.0;
  double beyond_2 = 0.0;  // shares of the windows
  double beyond_3 = 0.0;
  std::size_t trimmed = 0;  // left out by the robust fit
};

struct ErrorModelFit {
  std::size_t range_windows = 0;    // windows used for kR (and c_s)
  std::size_t heading_windows = 0;  // windows used for kθ, kD (and c_θ, δ)
  FittedParameter k_range_m2_per_m;     // χ² interval
  FittedParameter k_turn_rad2_per_rad;  // Wald interval from the Fisher information
  FittedParameter k_drift_rad2_per_m;
  bool systematic = false;
  FittedParameter distance_scale;   // c_s
  FittedParameter turn_scale;       // c_θ
  FittedParameter drift_rad_per_m;  // δ, per corrected metre
  int iterations = 0;               // of the alternating fit, until it settled
  // What the windows could identify; a constant that is not fitted is NaN
  // and the reason says why in a user's words. kR needs windows that drive
  // straight; kθ and kD together need turns in place beside straight
  // stretches, either alone only its own kind of window (a log that only
  // turns in place gives kθ, with c_θ; one that only drives straight, kD, with δ).
  bool range_fitted = true;
  std::string range_not_fitted_because;
  bool turn_fitted = true, drift_fitted = true;
  bool heading_fitted = true;  // both kθ and kD
  std::string heading_not_fitted_because;  // why one or both are not
  // Every constant fitted: a model to paste, and to check.
  bool complete() const { return range_fitted && heading_fitted; }
  bool robust = false;
  ResidualSpread range_spread, heading_spread;  // over every window used, trimmed ones too

  OdometryErrorModel model() const;
  OdometryCorrection correction() const;
};

struct ErrorModelFitOptions {
  bool systematic = false;
  bool robust = false;
  double min_travel_m = 0.02;         // windows travelling less say nothing of kR
  double max_turn_for_range_rad = 0.1;
};

// Whether the truth's heading follows the odometry's over the windows that
// move (their turns differ by under a microradian RMS): a truth heading
// derived from the odometry, which says nothing of its heading error, nor of
// the clocks' offset (its turn rate is the odometry's own).
bool truth_heading_follows_odometry(const std::vector<MotionWindow>& windows);

// Fits what the windows identify (above). Throws std::invalid_argument, in
// words, when they identify nothing: fewer than 3 windows drive straight
// and fewer than 3 move at all.
ErrorModelFit fit_error_model(const std::vector<MotionWindow>& windows, const ErrorModelFitOptions& options = {});

// The normalized residuals of the windows under a fit: distance (over the
// range windows) and heading (over the heading windows; empty when the
// heading was not fitted), for plots against the model.
struct NormalizedResidual {
  double z = 0.0;
  double travelled_m = 0.0;
  double turned_rad = 0.0;
};
std::vector<NormalizedResidual> range_residuals(const std::vector<MotionWindow>& windows, const ErrorModelFit& fit,
                                                const ErrorModelFitOptions& options = {});
std::vector<NormalizedResidual> heading_residuals(const std::vector<MotionWindow>& windows, const ErrorModelFit& fit);

}  // namespace driftlab
