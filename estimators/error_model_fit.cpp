// SPDX-License-Identifier: Apache-2.0
#include "estimators/error_model_fit.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Dense>

#include "estimators/pose2.h"
#include "estimators/statistics.h"

namespace driftlab {

namespace {

constexpr double kZ95 = 1.959963984540054;
// Windows whose motion is below these carry no heading variance to speak of.
constexpr double kStillTravel_m = 1e-3;
constexpr double kStillTurn_rad = 1e-3;
constexpr double kSmallestVariance = 1e-18;

FittedParameter wald(double value, double variance) {
  const double se = std::sqrt(std::max(variance, 0.0));
  return {value, value - kZ95 * se, value + kZ95 * se};
}

}  // namespace

OdometryErrorModel ErrorModelFit::model() const {
  OdometryErrorModel m;
  m.k_range_m2_per_m = k_range_m2_per_m.value;
  m.k_turn_rad2_per_rad = k_turn_rad2_per_rad.value;
  m.k_drift_rad2_per_m = k_drift_rad2_per_m.value;
  return m;
}

OdometryCorrection ErrorModelFit::correction() const {
  OdometryCorrection c;
  c.distance_scale = distance_scale.value;
  c.turn_scale = turn_scale.value;
  c.drift_rad_per_m = drift_rad_per_m.value;
  return c;
}

namespace {

constexpr double kTrimZ = 3.0;
constexpr double kTrimmedVariance = 0.9733369246625415;  // E[z² | |z| < 3] for a standard normal
constexpr int kMostTrimRounds = 20;
// A truth heading whose turn matches the odometry's within this (RMS over
// the windows) was not measured apart from it: no heading sensor is this good.
constexpr double kFollowsOdometry_rad = 1e-6;

bool is_range_window(const MotionWindow& w, const ErrorModelFitOptions& options) {
  return w.travelled_m >= options.min_travel_m && w.turned_rad <= options.max_turn_for_range_rad;
}
bool is_heading_window(const MotionWindow& w) { return w.travelled_m >= kStillTravel_m || w.turned_rad >= kStillTurn_rad; }

FittedParameter clipped(FittedParameter p) {
  p.low = std::max(p.low, 0.0);
  return p;
}

FittedParameter scaled(FittedParameter p, double factor) { return {p.value * factor, p.low * factor, p.high * factor}; }

struct RangeFit {
  double c_s = 1.0;
  FittedParameter k_range, distance_scale{1.0, 1.0, 1.0};
};

// c_s in closed form (weights 1/s), then kR per corrected metre with its χ² interval.
RangeFit fit_range(const std::vector<const MotionWindow*>& range, bool systematic) {
  RangeFit r;
  if (systematic) {
    double num = 0.0, den = 0.0;
    for (const MotionWindow* w : range) {
      num += w->true_distance_m * w->odometry_distance_m / w->travelled_m;
      den += w->odometry_distance_m * w->odometry_distance_m / w->travelled_m;
    }
    r.c_s = num / den;
  }
  double sum = 0.0;
  for (const MotionWindow* w : range) {
    const double e = w->true_distance_m - r.c_s * w->odometry_distance_m;
    sum += e * e / (std::abs(r.c_s) * w->travelled_m);
  }
  const double dof = static_cast<double>(range.size()) - (systematic ? 1.0 : 0.0);
  const double k_range = sum / dof;
  r.k_range = {k_range, sum / chi_square_quantile(0.975, dof), sum / chi_square_quantile(0.025, dof)};
  if (systematic) {
    double den = 0.0;
    for (const MotionWindow* w : range) {
      den += w->odometry_distance_m * w->odometry_distance_m / (k_range * std::abs(r.c_s) * w->travelled_m);
    }
    r.distance_scale = wald(r.c_s, 1.0 / den);
  }
  return r;
}

struct SingleHeadingFit {
  FittedParameter k;          // kθ or kD, χ² interval
  FittedParameter mean_term;  // c_θ or δ
};

struct HeadingFit {
  double k_turn = 0.0, k_drift = 0.0, c_theta = 1.0, drift = 0.0;
  Eigen::Matrix2d mean_information = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d variance_information = Eigen::Matrix2d::Zero();
  int iterations = 0;
};

double heading_residual(const MotionWindow& w, double c_theta, double drift, double c_s) {
  return wrap_angle(w.true_turn_rad - (c_theta * w.odometry_turn_rad + drift * c_s * w.signed_travel_m));
}

// Alternates the mean (weighted least squares for c_θ, δ) and the variances
// (iteratively reweighted least squares on e², whose fixed point is the
// maximum-likelihood kθ, kD), until both settle.
HeadingFit fit_heading(const std::vector<const MotionWindow*>& heading, double c_s, bool systematic) {
  HeadingFit h;
  const std::size_t n = heading.size();
  Eigen::VectorXd a(n), s(n), e2(n);
  for (int iteration = 1; iteration <= 200; ++iteration) {
    h.iterations = iteration;
    for (std::size_t j = 0; j < n; ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      a[i] = std::abs(h.c_theta) * heading[j]->turned_rad;  // corrected radians
      s[i] = std::abs(c_s) * heading[j]->travelled_m;       // corrected metres
      const double e = heading_residual(*heading[j], h.c_theta, h.drift, c_s);
      e2[i] = e * e;
    }
    // Variances: start from equal weights, then 1/σ⁴.
    double new_turn = h.k_turn, new_drift = h.k_drift;
    for (int inner = 0; inner < 50; ++inner) {
      Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
      Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
      for (std::size_t j = 0; j < n; ++j) {
        const auto i = static_cast<Eigen::Index>(j);
        const double variance = std::max(new_turn * a[i] + new_drift * s[i], kSmallestVariance);
        const double weight = (iteration == 1 && inner == 0) ? 1.0 : 1.0 / (variance * variance);
        const Eigen::Vector2d x(a[i], s[i]);
        normal += weight * x * x.transpose();
        rhs += weight * x * e2[i];
      }
      Eigen::Vector2d k = normal.ldlt().solve(rhs);
      // Variances cannot be negative: fit the other one alone.
      if (k[0] < 0.0) k = Eigen::Vector2d(0.0, std::max(rhs[1] / normal(1, 1), 0.0));
      if (k[1] < 0.0) k = Eigen::Vector2d(std::max(rhs[0] / normal(0, 0), 0.0), 0.0);
      const bool settled = std::abs(k[0] - new_turn) <= 1e-10 * std::abs(k[0]) && std::abs(k[1] - new_drift) <= 1e-10 * std::abs(k[1]);
      new_turn = k[0];
      new_drift = k[1];
      h.variance_information = 0.5 * normal;  // Fisher information of (kθ, kD) at these weights
      if (settled) break;
    }
    const bool variances_settled =
        std::abs(new_turn - h.k_turn) <= 1e-9 * new_turn && std::abs(new_drift - h.k_drift) <= 1e-9 * new_drift;
    h.k_turn = new_turn;
    h.k_drift = new_drift;
    if (!systematic) {
      if (variances_settled) break;
      continue;
    }
    // Mean: (c_θ, δ) by weighted least squares, weights 1/σ², δ per corrected metre.
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      const double variance = std::max(h.k_turn * a[i] + h.k_drift * s[i], kSmallestVariance);
      const Eigen::Vector2d x(heading[j]->odometry_turn_rad, c_s * heading[j]->signed_travel_m);
      // The truth's turn, unwrapped to lie near the odometry's.
      const double target = heading[j]->odometry_turn_rad + wrap_angle(heading[j]->true_turn_rad - heading[j]->odometry_turn_rad);
      normal += x * x.transpose() / variance;
      rhs += x * target / variance;
    }
    const Eigen::Vector2d mean = normal.ldlt().solve(rhs);
    const bool mean_settled = std::abs(mean[0] - h.c_theta) <= 1e-12 && std::abs(mean[1] - h.drift) <= 1e-12;
    h.c_theta = mean[0];
    h.drift = mean[1];
    h.mean_information = normal;
    if (variances_settled && mean_settled) break;
  }
  return h;
}

ResidualSpread spread_of(const std::vector<NormalizedResidual>& residuals) {
  ResidualSpread r;
  r.windows = residuals.size();
  if (residuals.empty()) return r;
  double m2 = 0.0, m4 = 0.0;
  for (const NormalizedResidual& x : residuals) {
    m2 += x.z * x.z;
    m4 += x.z * x.z * x.z * x.z;
    r.beyond_2 += std::abs(x.z) > 2.0;
    r.beyond_3 += std::abs(x.z) > 3.0;
  }
  const double n = static_cast<double>(residuals.size());
  m2 /= n;
  m4 /= n;
  r.std_dev = std::sqrt(m2);
  r.excess_kurtosis = m2 > 0.0 ? m4 / (m2 * m2) - 3.0 : 0.0;
  r.beyond_2 /= n;
  r.beyond_3 /= n;
  return r;
}

// RMS over the windows of the truth's turn less the odometry's.
double turn_difference_rms(const std::vector<const MotionWindow*>& heading) {
  double squares = 0.0;
  for (const MotionWindow* w : heading) {
    const double e = wrap_angle(w->true_turn_rad - w->odometry_turn_rad);
    squares += e * e;
  }
  return std::sqrt(squares / static_cast<double>(heading.size()));
}

// What motion the windows that move hold: whether the truth's heading
// follows the odometry's, and the sums that say whether kθ can be told from
// kD (the columns a and s of the heading's variance, Σa², Σs², Σa·s).
struct HeadingMotion {
  double turn_difference_rms = 0.0;
  double aa = 0.0, ss = 0.0, as = 0.0;
  bool follows_odometry() const { return turn_difference_rms < kFollowsOdometry_rad; }
  bool turns_only() const { return ss == 0.0 && aa > 0.0; }     // no window travels: kθ alone
  bool straight_only() const { return aa == 0.0 && ss > 0.0; }  // no window turns: kD alone
};

HeadingMotion heading_motion(const std::vector<const MotionWindow*>& heading) {
  HeadingMotion m;
  m.turn_difference_rms = turn_difference_rms(heading);
  for (const MotionWindow* w : heading) {
    m.aa += w->turned_rad * w->turned_rad;
    m.ss += w->travelled_m * w->travelled_m;
    m.as += w->turned_rad * w->travelled_m;
  }
  return m;
}

// Why the heading's variances cannot be fitted from these windows, or "".
std::string heading_unidentifiable(const std::vector<const MotionWindow*>& heading) {
  const HeadingMotion m = heading_motion(heading);
  char text[300];
  if (m.follows_odometry()) {
    std::snprintf(text, sizeof text,
                  "the truth's heading follows the odometry's (the turns differ by %.2g rad RMS over %zu windows): it was "
                  "not measured apart from the odometry (derived from it?), so it says nothing of the odometry's heading error",
                  m.turn_difference_rms, heading.size());
    return text;
  }
  if (m.aa == 0.0) return "no window turns: kθ cannot be told from kD (drive turns in place as well as straight stretches)";
  if (m.ss == 0.0) return "no window travels: kD cannot be told from kθ (drive straight stretches as well as turns)";
  if (m.as / std::sqrt(m.aa * m.ss) > 0.9999) {
    return "every window turns in proportion to its travel: kθ cannot be told from kD (drive turns in place and straight "
           "stretches)";
  }
  return "";
}

// One heading variance alone, var = k·x with x the window's corrected turn
// (turns) or travel: the maximum-likelihood k = Σ(e²/x)/dof with its χ²
// interval, as kR's; when systematic, the mean's one term too (c_θ, or δ per
// corrected metre) by weighted least squares (weights 1/x: the variance's
// own, up to k), with its Wald interval.
SingleHeadingFit fit_heading_alone(const std::vector<const MotionWindow*>& heading, bool turns, double c_s, bool systematic) {
  SingleHeadingFit one;
  double term = turns ? 1.0 : 0.0;  // c_θ or δ, as the estimators' default correction has them
  const auto regressor = [&](const MotionWindow& w) { return turns ? w.odometry_turn_rad : c_s * w.signed_travel_m; };
  const auto target = [](const MotionWindow& w) {  // the truth's turn, unwrapped to lie near the odometry's
    return w.odometry_turn_rad + wrap_angle(w.true_turn_rad - w.odometry_turn_rad);
  };
  const auto size = [&](const MotionWindow& w, double c) {
    return std::max(turns ? std::abs(c) * w.turned_rad : std::abs(c_s) * w.travelled_m, kSmallestVariance);
  };
  if (systematic) {
    double num = 0.0, den = 0.0;
    for (const MotionWindow* w : heading) {
      const double r = regressor(*w), x = size(*w, 1.0);
      num += r * (target(*w) - (turns ? 0.0 : w->odometry_turn_rad)) / x;
      den += r * r / x;
    }
    term = num / den;
  }
  double sum = 0.0, information = 0.0;
  for (const MotionWindow* w : heading) {
    const double predicted = turns ? term * w->odometry_turn_rad : w->odometry_turn_rad + term * c_s * w->signed_travel_m;
    const double e = target(*w) - predicted, x = size(*w, term);
    sum += e * e / x;
    information += regressor(*w) * regressor(*w) / x;
  }
  const double dof = static_cast<double>(heading.size()) - (systematic ? 1.0 : 0.0);
  const double k = sum / dof;
  one.k = {k, sum / chi_square_quantile(0.975, dof), sum / chi_square_quantile(0.025, dof)};
  one.mean_term = systematic ? wald(term, k / information) : FittedParameter{term, term, term};
  return one;
}

// kR and c_s into `fit` (trimmed when robust: the windows kept are those
// within ±3σ of the fit of the last round), or why not; returns c_s (1 when
// not fitted), which the heading's fit needs.
double fit_distance(const std::vector<const MotionWindow*>& range, const ErrorModelFitOptions& options, double variance_factor,
                    ErrorModelFit* out) {
  ErrorModelFit& fit = *out;
  const double nan = std::nan("");
  std::vector<const MotionWindow*> kept = range;
  RangeFit r;
  if (range.size() < 3) {
    fit.range_fitted = false;
    char why[200];
    std::snprintf(why, sizeof why,
                  "the log never drives straight: kR needs windows that travel at least %g cm turning under %g rad, and %zu "
                  "do (3 are needed)", 100.0 * options.min_travel_m, options.max_turn_for_range_rad, range.size());
    fit.range_not_fitted_because = why;
    fit.k_range_m2_per_m = {nan, nan, nan};
    fit.distance_scale = options.systematic ? FittedParameter{nan, nan, nan} : FittedParameter{1.0, 1.0, 1.0};
    return 1.0;
  }
  r = fit_range(kept, options.systematic);
  for (int round = 0; options.robust && round < kMostTrimRounds; ++round) {
    const double k = r.k_range.value * variance_factor;
    std::vector<const MotionWindow*> next;
    for (const MotionWindow* w : range) {
      const double e = w->true_distance_m - r.c_s * w->odometry_distance_m;
      if (e * e <= kTrimZ * kTrimZ * k * std::abs(r.c_s) * w->travelled_m) next.push_back(w);
    }
    if (next == kept || next.size() < 3) break;
    kept = next;
    r = fit_range(kept, options.systematic);
  }
  fit.k_range_m2_per_m = scaled(r.k_range, variance_factor);
  fit.distance_scale = r.distance_scale;
  fit.range_spread.trimmed = range.size() - kept.size();
  return r.c_s;
}

// Windows of one kind only (and a truth heading measured apart): that
// kind's constant alone, kθ for turns in place, kD for straight stretches.
void fit_one_kind_of_heading(const std::vector<const MotionWindow*>& heading, const ErrorModelFitOptions& options, double c_s,
                             double variance_factor, ErrorModelFit* fit) {
  const HeadingMotion motion = heading_motion(heading);
  if (motion.follows_odometry() || !(motion.turns_only() || motion.straight_only())) return;
  const SingleHeadingFit one = fit_heading_alone(heading, motion.turns_only(), c_s, options.systematic);
  if (motion.turns_only()) {
    fit->turn_fitted = true;
    fit->k_turn_rad2_per_rad = scaled(one.k, variance_factor);
    if (options.systematic) fit->turn_scale = one.mean_term;
  } else {
    fit->drift_fitted = true;
    fit->k_drift_rad2_per_m = scaled(one.k, variance_factor);
    if (options.systematic) fit->drift_rad_per_m = one.mean_term;
  }
}

}  // namespace

std::vector<NormalizedResidual> range_residuals(const std::vector<MotionWindow>& windows, const ErrorModelFit& fit,
                                                const ErrorModelFitOptions& options) {
  std::vector<NormalizedResidual> out;
  if (!fit.range_fitted) return out;
  const double c_s = fit.distance_scale.value;
  for (const MotionWindow& w : windows) {
    if (!is_range_window(w, options)) continue;
    const double e = w.true_distance_m - c_s * w.odometry_distance_m;
    out.push_back({e / std::sqrt(std::max(fit.k_range_m2_per_m.value * std::abs(c_s) * w.travelled_m, kSmallestVariance)),
                   w.travelled_m, w.turned_rad});
  }
  return out;
}

std::vector<NormalizedResidual> heading_residuals(const std::vector<MotionWindow>& windows, const ErrorModelFit& fit) {
  std::vector<NormalizedResidual> out;
  if (!fit.turn_fitted && !fit.drift_fitted) return out;
  // A constant not fitted (a log of one kind of motion) contributes nothing: its windows have none of that motion.
  const auto or_zero = [](double x) { return std::isnan(x) ? 0.0 : x; };
  const double c_s = std::isnan(fit.distance_scale.value) ? 1.0 : fit.distance_scale.value;
  const double c_theta = std::isnan(fit.turn_scale.value) ? 1.0 : fit.turn_scale.value;
  for (const MotionWindow& w : windows) {
    if (!is_heading_window(w)) continue;
    const double e = heading_residual(w, c_theta, or_zero(fit.drift_rad_per_m.value), c_s);
    const double variance = or_zero(fit.k_turn_rad2_per_rad.value) * std::abs(c_theta) * w.turned_rad +
                            or_zero(fit.k_drift_rad2_per_m.value) * std::abs(c_s) * w.travelled_m;
    out.push_back({e / std::sqrt(std::max(variance, kSmallestVariance)), w.travelled_m, w.turned_rad});
  }
  return out;
}

bool truth_heading_follows_odometry(const std::vector<MotionWindow>& windows) {
  std::vector<const MotionWindow*> heading;
  for (const MotionWindow& w : windows) {
    if (is_heading_window(w)) heading.push_back(&w);
  }
  return !heading.empty() && heading_motion(heading).follows_odometry();
}

ErrorModelFit fit_error_model(const std::vector<MotionWindow>& windows, const ErrorModelFitOptions& options) {
  std::vector<const MotionWindow*> range, heading;
  for (const MotionWindow& w : windows) {
    if (is_range_window(w, options)) range.push_back(&w);
    if (is_heading_window(w)) heading.push_back(&w);
  }
  if (range.size() < 3 && heading.size() < 3) {
    throw std::invalid_argument("the log has too few windows that move to fit anything: " + std::to_string(range.size()) +
                                " drive straight (3 are needed for kR) and " + std::to_string(heading.size()) +
                                " move at all (3 are needed for kθ and kD); give a longer log or a shorter --window-s");
  }
  ErrorModelFit fit;
  fit.systematic = options.systematic;
  fit.robust = options.robust;
  fit.range_windows = range.size();
  fit.heading_windows = heading.size();
  const double variance_factor = options.robust ? 1.0 / kTrimmedVariance : 1.0;

  const double nan = std::nan("");
  const double c_s = fit_distance(range, options, variance_factor, &fit);
  fit.heading_not_fitted_because = heading.size() < 3 ? "only " + std::to_string(heading.size()) +
                                                            " windows move (3 are needed for kθ and kD)"
                                                      : heading_unidentifiable(heading);
  fit.heading_fitted = fit.heading_not_fitted_because.empty();
  if (!fit.heading_fitted) {
    fit.k_turn_rad2_per_rad = fit.k_drift_rad2_per_m = {nan, nan, nan};
    fit.turn_scale = options.systematic ? FittedParameter{nan, nan, nan} : FittedParameter{1.0, 1.0, 1.0};
    fit.drift_rad_per_m = options.systematic ? FittedParameter{nan, nan, nan} : FittedParameter{0.0, 0.0, 0.0};
    fit.turn_fitted = fit.drift_fitted = false;
    if (heading.size() >= 3) fit_one_kind_of_heading(heading, options, c_s, variance_factor, &fit);
  } else {
    std::vector<const MotionWindow*> kept_heading = heading;
    HeadingFit h = fit_heading(kept_heading, c_s, options.systematic);
    for (int round = 0; options.robust && round < kMostTrimRounds; ++round) {
      std::vector<const MotionWindow*> next;
      for (const MotionWindow* w : heading) {
        const double e = heading_residual(*w, h.c_theta, h.drift, c_s);
        const double variance = variance_factor * (h.k_turn * std::abs(h.c_theta) * w->turned_rad +
                                                   h.k_drift * std::abs(c_s) * w->travelled_m);
        if (e * e <= kTrimZ * kTrimZ * variance) next.push_back(w);
      }
      if (next == kept_heading || next.size() < 3) break;
      kept_heading = next;
      h = fit_heading(kept_heading, c_s, options.systematic);
    }
    fit.heading_spread.trimmed = heading.size() - kept_heading.size();
    fit.iterations = h.iterations;
    const Eigen::Matrix2d variance_covariance = h.variance_information.inverse();
    fit.k_turn_rad2_per_rad = clipped(scaled(wald(h.k_turn, variance_covariance(0, 0)), variance_factor));
    fit.k_drift_rad2_per_m = clipped(scaled(wald(h.k_drift, variance_covariance(1, 1)), variance_factor));
    if (options.systematic) {
      const Eigen::Matrix2d mean_covariance = h.mean_information.inverse();
      fit.turn_scale = wald(h.c_theta, mean_covariance(0, 0) * variance_factor);
      fit.drift_rad_per_m = wald(h.drift, mean_covariance(1, 1) * variance_factor);
    } else {
      fit.turn_scale = {1.0, 1.0, 1.0};
      fit.drift_rad_per_m = {0.0, 0.0, 0.0};
    }
  }
  const std::size_t range_trimmed = fit.range_spread.trimmed, heading_trimmed = fit.heading_spread.trimmed;
  fit.range_spread = spread_of(range_residuals(windows, fit, options));
  fit.range_spread.trimmed = range_trimmed;
  fit.heading_spread = spread_of(heading_residuals(windows, fit));
  fit.heading_spread.trimmed = heading_trimmed;
  return fit;
}

}  // namespace driftlab
