// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/samples_type.h"

#include <cmath>

#include "estimators/sampled_pose.h"

namespace driftlab {

namespace {

// At the most, while an mcl resamples KLD-adaptively (monte_carlo_localization.h),
// and 2.5 KB a block of 1024 (its random stream).
constexpr double kSampleBytes = 83.0;

SamplesTypeSettings read_samples(YamlMap& entry, const EstimatorReading&) {
  const OdometryBelief belief = read_odometry_belief(entry);
  SampledPoseSettings samples = read_sampled_pose_settings(entry);
  return {belief.correction, belief.error_model, samples, read_systematic_prior_block(entry)};
}

std::unique_ptr<PoseEstimator> make_samples(const EstimatorContext& context, const SamplesTypeSettings& settings) {
  auto samples = std::make_unique<SampledPoseEstimator>(context.name, context.geometry, settings.error_model,
                                                        settings.correction, context.X_map_base_start,
                                                        settings.samples, context.random_stream());
  if (!context.start_covariance.isZero()) samples->spread_start(context.start_covariance);
  if (settings.systematic_prior) samples->carry_systematic_error(*settings.systematic_prior);
  return samples;
}

}  // namespace

SampledPoseSettings read_sampled_pose_settings(YamlMap& entry) {
  SampledPoseSettings samples;
  samples.count = static_cast<std::size_t>(
      entry.integer("count", static_cast<std::int64_t>(samples.count), 2, kMostSamples));
  samples.estimate = choice(entry, "estimate", samples.estimate,
                            {{"mean", SampledPoseSettings::Estimate::kMean},
                             {"heaviest_cluster", SampledPoseSettings::Estimate::kHeaviestCluster}});
  if (entry.has("cluster_bins")) {
    YamlMap bins = entry.map("cluster_bins");
    samples.cluster_bins.cell_m = bins.number("cell_m", samples.cluster_bins.cell_m, {1e-3, 1e3, false});
    samples.cluster_bins.heading_rad =
        bins.number("heading_rad", samples.cluster_bins.heading_rad, {1e-3, 2.0 * M_PI, false});
    bins.finish();
  }
  samples.update_distance_m = entry.number("update_distance_m", samples.update_distance_m, kNonNegative);
  samples.update_angle_rad = entry.number("update_angle_rad", samples.update_angle_rad, kNonNegative);
  samples.normal_sampler = choice(entry, "normal_sampler", samples.normal_sampler,
                                  {{"polar", NormalSamplerKind::kPolar}, {"table", NormalSamplerKind::kTable}});
  return samples;
}

HeldMemory sample_set_memory(const std::string& estimator, const SampledPoseSettings& samples) {
  return {static_cast<double>(samples.count) * kSampleBytes,
          std::to_string(samples.count) + " samples (estimators." + estimator + ".count)"};
}

const EstimatorType& samples_estimator_type() {
  static const EstimatorType type = [] {
    EstimatorType t = typed_estimator_type("samples", read_samples, make_samples);
    t.held_memory = [](const EstimatorConfig& config, const WorldDescription&) {
      return std::vector<HeldMemory>{sample_set_memory(config.name, config.settings_as<SamplesTypeSettings>()->samples)};
    };
    return t;
  }();
  return type;
}

}  // namespace driftlab
