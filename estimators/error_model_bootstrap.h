// SPDX-License-Identifier: Apache-2.0
// The error model's 95% intervals from a moving-block bootstrap over time
// (Künsch 1989), not from independent windows. Consecutive windows of a
// real log err together (a slipping stretch, a controller's slow swing):
// their distance errors can correlate at 0.6, and intervals that take them
// as independent are then too narrow. The bootstrap draws blocks of
// consecutive windows with replacement until it has as many windows as the
// log, fits each such resampled log, and takes each constant's 2.5% and
// 97.5% percentiles over the fits; a block keeps within it the dependence
// the windows have. Block length: n^(1/3) windows, at least 5, the rate
// for percentiles of a smooth statistic (Hall, Horowitz and Jing 1995).
// The resampling draws from a RandomStream of its own, so the intervals are
// the same at every run.
#pragma once

#include <cstddef>
#include <vector>

#include "estimators/error_model_fit.h"

namespace driftlab {

struct BlockBootstrapSettings {
  int replicates = 200;
  std::size_t block_windows = 0;  // 0: n^(1/3), at least 5
};

struct BlockBootstrap {
  bool applied = false;     // the intervals are the bootstrap's
  int replicates = 0;       // that fitted (a resampled log short of a kind of window is left out)
  std::size_t block_windows = 0;
  // The lag-1 correlation of consecutive windows' normalized residuals under
  // the fit: 0 for independent windows.
  double range_lag1_correlation = 0.0;
  double heading_lag1_correlation = 0.0;
};

// Replaces the intervals of `fit` (fitted on `windows`, in time order, with
// `options`) with the bootstrap's; the values stay. With fewer than half
// the replicates fitting, the intervals stay as they are and replicates says so.
BlockBootstrap bootstrap_intervals(const std::vector<MotionWindow>& windows, const ErrorModelFitOptions& options,
                                   ErrorModelFit* fit, const BlockBootstrapSettings& settings = {});

}  // namespace driftlab
