// SPDX-License-Identifier: Apache-2.0
// The time offset `driftlab score --estimate-offset` finds: exact where the
// estimate is the truth on another clock, and, where it also drifts and is
// noisy, an interval that covers the true offset as often as it says.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "estimators/random_stream.h"
#include "estimators/sample_summary.h"
#include "sim/logs/time_offset.h"
#include "sim/logs/truth_log.h"

namespace driftlab {
namespace {

// A robot's true path at 100 Hz over `duration_s`: stretches of 1 to 5 s,
// each with its own speed (a quarter of them standing still) and turn rate.
Trajectory wandering_truth(std::uint64_t seed, double duration_s) {
  RandomStream random(seed, "wandering truth");
  Trajectory truth;
  Pose2 pose;
  double v = 0.0, w = 0.0, change_at = 0.0;
  for (int i = 0; 0.01 * i <= duration_s; ++i) {
    const double t = 0.01 * i;
    if (t >= change_at) {
      const bool still = random.uniform01() < 0.25;
      v = still ? 0.0 : 0.1 + 0.4 * random.uniform01();
      w = still ? 0.0 : -0.6 + 1.2 * random.uniform01();
      change_at = t + 1.0 + 4.0 * random.uniform01();
    }
    truth.push_back({t, pose});
    pose = pose.compose({0.01 * v, 0.0, 0.01 * w});
  }
  return truth;
}

// The truth at 10 Hz as a clock `offset_s` behind would stamp it: the pose
// at t + offset stamped t, composed with a random-walk drift (σ per step in
// metres and radians) and white noise on the position.
Trajectory late_estimate(const Trajectory& truth, double offset_s, std::uint64_t seed, double drift_sigma, double noise_sigma_m) {
  RandomStream random(seed, "late estimate");
  Trajectory estimate;
  Pose2 drift;
  for (int k = 0; 0.1 * k + 2.0 <= truth.back().t_s - 2.0; ++k) {
    const double t = 0.1 * k + 2.0;
    Pose2 at;
    interpolate_truth(truth, t + offset_s, 1.0, &at);
    drift = drift.compose({random.normal(0.0, drift_sigma), random.normal(0.0, drift_sigma), random.normal(0.0, drift_sigma)});
    Pose2 p = drift.compose(at);
    p.x_m += random.normal(0.0, noise_sigma_m);
    p.y_m += random.normal(0.0, noise_sigma_m);
    estimate.push_back({t, p});
  }
  return estimate;
}

TEST(TimeOffset, TheTruthOnAnotherClockIsFoundToAMicrosecond) {
  const Trajectory truth = wandering_truth(1, 120.0);
  for (const double offset_s : {0.2371, -0.0437, 0.0}) {
    const TimeOffsetEstimate found = estimate_time_offset(truth, late_estimate(truth, offset_s, 1, 0.0, 0.0), 1.0,
                                                          TrajectoryAlignment::kNone);
    EXPECT_NEAR(found.offset_s, offset_s, 1e-6);
    EXPECT_LT(found.high_s - found.low_s, 1e-5);
    EXPECT_LT(found.rms_relative_error, 1e-5);
  }
}

// In another frame the relative motion is the same: aligned or not, the same offset.
TEST(TimeOffset, AnEstimateInAnotherFrameGivesTheSameOffset) {
  const Trajectory truth = wandering_truth(2, 120.0);
  Trajectory moved = late_estimate(truth, 0.15, 2, 0.0, 0.0);
  for (TimedPose& p : moved) p.pose = Pose2{3.0, -1.0, 0.8}.compose(p.pose);
  for (const TrajectoryAlignment how : {TrajectoryAlignment::kNone, TrajectoryAlignment::kSe2}) {
    EXPECT_NEAR(estimate_time_offset(truth, moved, 1.0, how).offset_s, 0.15, 1e-6);
  }
}

// Drifting, noisy estimates of 40 seeded paths: the 95% interval holds the
// true offset in at least 34 of the 40 (38 with these seeds). An interval
// that held it with probability 0.95 would fail this with probability 0.003
// (binomial); one that held it with 0.8 would pass it with 0.29 only. The
// point estimate is within 20 ms of the truth every time, where the drift
// moves the estimate 2 mm and 2 mrad a step of 0.1 s.
TEST(TimeOffset, ItsIntervalCoversTheTrueOffsetAsOftenAsItSays) {
  std::size_t covered = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Trajectory truth = wandering_truth(seed, 150.0);
    const double offset_s = -0.3 + 0.6 * RandomStream(seed, "offset").uniform01();
    const TimeOffsetEstimate found =
        estimate_time_offset(truth, late_estimate(truth, offset_s, seed, 0.002, 0.005), 1.0, TrajectoryAlignment::kNone);
    covered += found.low_s <= offset_s && offset_s <= found.high_s;
    EXPECT_NEAR(found.offset_s, offset_s, 0.02) << "seed " << seed;
  }
  EXPECT_GE(covered, 34u);
}

TEST(TimeOffset, WhatCannotShowAnOffsetIsRefused) {
  Trajectory still;
  for (int i = 0; i < 2000; ++i) still.push_back({0.01 * i, Pose2{1.0, 2.0, 0.3}});
  EXPECT_THROW(estimate_time_offset(still, still, 1.0, TrajectoryAlignment::kNone), std::invalid_argument);
  const Trajectory truth = wandering_truth(3, 30.0);
  // A search wider than the estimate leaves no pose whose t ± S the truth spans.
  EXPECT_THROW(estimate_time_offset(truth, late_estimate(truth, 0.1, 3, 0.0, 0.0), 20.0, TrajectoryAlignment::kNone),
               std::invalid_argument);
  EXPECT_THROW(estimate_time_offset(truth, truth, 0.0, TrajectoryAlignment::kNone), std::invalid_argument);
  EXPECT_THROW(estimate_time_offset(truth, truth, 1e9, TrajectoryAlignment::kNone), std::invalid_argument);
}

}  // namespace
}  // namespace driftlab
