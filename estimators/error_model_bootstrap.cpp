// SPDX-License-Identifier: Apache-2.0
#include "estimators/error_model_bootstrap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "estimators/random_stream.h"

namespace driftlab {

namespace {

// The q-quantile of sorted values, linearly between order statistics.
double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

double lag1_correlation(const std::vector<NormalizedResidual>& residuals) {
  if (residuals.size() < 3) return 0.0;
  double mean = 0.0;
  for (const NormalizedResidual& r : residuals) mean += r.z;
  mean /= static_cast<double>(residuals.size());
  double lagged = 0.0, spread = 0.0;
  for (std::size_t i = 0; i < residuals.size(); ++i) {
    spread += (residuals[i].z - mean) * (residuals[i].z - mean);
    if (i > 0) lagged += (residuals[i].z - mean) * (residuals[i - 1].z - mean);
  }
  return spread > 0.0 ? lagged / spread : 0.0;
}

// Each fitted constant, as the fit holds it: where its value lives, and whether it is a variance (clipped at 0).
struct Constant {
  FittedParameter ErrorModelFit::*member;
  bool variance;
};

}  // namespace

BlockBootstrap bootstrap_intervals(const std::vector<MotionWindow>& windows, const ErrorModelFitOptions& options,
                                   ErrorModelFit* fit, const BlockBootstrapSettings& settings) {
  BlockBootstrap result;
  result.range_lag1_correlation = lag1_correlation(range_residuals(windows, *fit, options));
  result.heading_lag1_correlation = lag1_correlation(heading_residuals(windows, *fit));
  const std::size_t n = windows.size();
  if (n < 2 || settings.replicates < 2) return result;
  std::size_t block = settings.block_windows;
  if (block == 0) block = std::max<std::size_t>(5, static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n)))));
  block = std::min(block, n);
  result.block_windows = block;

  // The constants the fit identified (a log of one kind of motion has some only).
  std::vector<Constant> constants;
  for (const auto& [fitted, variance, scale] :
       {std::tuple{fit->range_fitted, &ErrorModelFit::k_range_m2_per_m, &ErrorModelFit::distance_scale},
        std::tuple{fit->turn_fitted, &ErrorModelFit::k_turn_rad2_per_rad, &ErrorModelFit::turn_scale},
        std::tuple{fit->drift_fitted, &ErrorModelFit::k_drift_rad2_per_m, &ErrorModelFit::drift_rad_per_m}}) {
    if (!fitted) continue;
    constants.push_back({variance, true});
    if (fit->systematic) constants.push_back({scale, false});
  }
  if (constants.empty()) return result;
  std::vector<std::vector<double>> draws(constants.size());
  RandomStream random(0, "error_model_bootstrap");
  std::vector<MotionWindow> resampled;
  resampled.reserve(n);
  const std::size_t starts = n - block + 1;
  for (int r = 0; r < settings.replicates; ++r) {
    resampled.clear();
    while (resampled.size() < n) {
      const std::size_t start = std::min(starts - 1, static_cast<std::size_t>(random.uniform01() * static_cast<double>(starts)));
      for (std::size_t i = start; i < start + block && resampled.size() < n; ++i) resampled.push_back(windows[i]);
    }
    ErrorModelFit replicate;
    try {
      replicate = fit_error_model(resampled, options);
    } catch (const std::invalid_argument&) {
      continue;  // too few windows of a kind drawn: this replicate says nothing
    }
    if (replicate.range_fitted != fit->range_fitted || replicate.turn_fitted != fit->turn_fitted ||
        replicate.drift_fitted != fit->drift_fitted) {
      continue;  // a resample that identifies other constants
    }
    for (std::size_t c = 0; c < constants.size(); ++c) draws[c].push_back((replicate.*constants[c].member).value);
  }
  result.replicates = static_cast<int>(draws[0].size());
  if (2 * result.replicates < settings.replicates) return result;
  for (std::size_t c = 0; c < constants.size(); ++c) {
    std::sort(draws[c].begin(), draws[c].end());
    FittedParameter& p = fit->*constants[c].member;
    p.low = quantile_of_sorted(draws[c], 0.025);
    p.high = quantile_of_sorted(draws[c], 0.975);
    if (constants[c].variance) p.low = std::max(p.low, 0.0);
  }
  result.applied = true;
  return result;
}

}  // namespace driftlab
