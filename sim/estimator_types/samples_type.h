// SPDX-License-Identifier: Apache-2.0
// `type: samples` (§3.3-3.4): the sampled pose, a set of samples moved by
// the sampling motion model, spread over the start covariance when it has one.
#pragma once

#include <optional>

#include "estimators/sampled_pose_settings.h"
#include "sim/estimator_types/estimator_type.h"
#include "sim/estimator_types/odometry_belief.h"

namespace driftlab {

struct SamplesTypeSettings {
  OdometryCorrection correction;
  OdometryErrorModel error_model;
  SampledPoseSettings samples;
  std::optional<SystematicErrorPrior> systematic_prior;  // a draw a sample, when given (sampled_pose.h)
};

// The most samples a set may hold: 32 bytes a sample at rest, 56 from a
// filter's first resampling on, 80 at most, so about 0.8 GB.
inline constexpr std::int64_t kMostSamples = 10'000'000;

// The set's keys, shared with `type: mcl`: count, estimate, cluster_bins,
// update_distance_m, update_angle_rad, normal_sampler.
SampledPoseSettings read_sampled_pose_settings(YamlMap& entry);

// The memory a set of `samples` holds, named after the entry's `count`.
HeldMemory sample_set_memory(const std::string& estimator, const SampledPoseSettings& samples);

const EstimatorType& samples_estimator_type();

}  // namespace driftlab
