// SPDX-License-Identifier: Apache-2.0
// Whether a fitted error model predicts motion it was not fitted on. A
// model's check on the very windows it was fitted to flatters it: on a log
// whose systematic error drifts, or whose windows err together, the fit
// absorbs what it saw and the Gaussian pose with it still looks consistent
// there. Here the log is cut into contiguous blocks in time (k-fold by
// time, or its first half against its second); for each block the model is
// fitted on the windows wholly outside it, and the Gaussian pose with that
// model replays the block alone, from the truth at the block's start. The
// blocks' NEES are pooled: the held-out check.
//
// A model holds out of sample when at most 10% of the held-out samples lie
// above the 3-dof χ² band (2.5% when consistent) and the truth lies inside
// the 95% ellipse at least 85% of the time: an optimistic model (one that
// claims less error than the robot makes on new data) fails; a cautious one
// passes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "estimators/error_model_fit.h"
#include "sim/logs/log_replay.h"

namespace driftlab {

enum class FitValidation { kKFold, kFirstHalf, kNone };

// Most and fewest blocks of a k-fold check.
constexpr int kFewestFolds = 2;
constexpr int kMostFolds = 20;

// The Gaussian pose with a model over a log or a part of it.
struct FitConsistency {
  bool checked = false;
  std::string not_checked_because;
  std::size_t samples = 0;          // with a NEES
  std::size_t degenerate = 0;       // whose covariance could not be inverted (counted above the band)
  double nees_mean = 0.0;           // over the samples with a finite NEES
  double nees_median = 0.0;
  double in_band = 0.0, below_band = 0.0, above_band = 0.0;  // shares of the 3-dof χ² band (2.5% to 97.5%)
  double in_95_fraction = 0.0;      // time inside the 95% position ellipse
  double ate_m = 0.0;               // RMS over the samples
};

// The shares a model must meet on held-out data.
constexpr double kHeldOutMostAboveBand = 0.10;
constexpr double kHeldOutLeastInEllipse = 0.85;

struct HeldOutCheck {
  FitValidation scheme = FitValidation::kNone;
  int folds = 0;                 // blocks checked against the others
  int folds_checked = 0;         // that had windows to fit and stamps to replay
  FitConsistency pooled;         // over every checked block
  bool holds = false;
  std::string fails_because;     // when it does not hold, in words
  std::string scheme_text() const;  // "5-fold by time", "the first half against the second"
};

// The replay config that runs only the Gaussian pose with `fit`'s model and
// correction, without sonar, snapshots or bounds, the truth offset applied.
ReplayConfig gaussian_check_config(const ReplayConfig& config, const ErrorModelFit& fit, double truth_time_offset_s);

// The Gaussian pose of `check` (gaussian_check_config's) over `logs`.
FitConsistency consistency_over(const ReplayConfig& check, ReplayLogs logs);

// The held-out check of a fit with `options` over `windows` (motion_windows'
// of the same logs, in time order); `logs` with the truth's offset applied.
HeldOutCheck validate_out_of_sample(const ReplayConfig& config, const ReplayLogs& logs, double truth_time_offset_s,
                                    const std::vector<MotionWindow>& windows, const ErrorModelFitOptions& options,
                                    FitValidation scheme, int folds);

}  // namespace driftlab
