// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_weigher.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <optional>
#include <utility>

#include "estimators/sine_table.h"

namespace driftlab {

SonarWeigher::SonarWeigher(const Map2D& map, const FreeSpace& free_space, const MclSettings& settings,
                           std::vector<Pose2> sonars_base, bool with_moments)
    : sonars_base_(std::move(sonars_base)),
      prefetch_(settings.prefetch),
      cell_order_(settings.cell_order),
      sonar_model_(settings.sonar_model),
      likelihood_row_(sonar_model_, 0.01, 0) {
  // The row's moments (tens of milliseconds) on a thread of their own while the cone table builds.
  auto moments_row = std::async(std::launch::async, [&] {
    std::optional<SonarLikelihoodRow> row;
    if (with_moments) row.emplace(sonar_model_);
    return row;
  });
  cone_table_ = SonarConeTable::shared(
      map, free_space,
      SonarConeTableSettings{settings.sonar_model.max_range_m, settings.cone_half_angle_rad, settings.rays_per_cone,
                             settings.sonar_model.reflection_limit_rad, settings.heading_step_rad});
  if (std::optional<SonarLikelihoodRow> row = moments_row.get()) likelihood_row_ = std::move(*row);
}

// What every sample's update shares for one reading.
struct SonarWeigher::ReadingGeometry {
  Pose2 X_sample_sonar;  // each sample's sonar: sample ∘ (pending odometry ∘ mount)
  double mount_cos = 1.0, mount_sin = 0.0;
};

void SonarWeigher::weigh_block(std::size_t first, std::size_t last, const WeighingSet& set,
                               const ReadingGeometry& reading, WeighingSums* sums) {
  const SineTable& trig = SineTable::instance();
  const std::vector<Pose2>& poses = set.samples.poses();
  std::vector<double>& weights = set.samples.mutable_weights();
  const Pose2& X = reading.X_sample_sonar;
  // A chunk at a time: locate every sample's entry (and prefetch it), then
  // weigh them, so that the chunk's table loads are in flight together.
  constexpr std::size_t kChunk = 64;
  struct Located {
    SonarConeTable::Place place;
    double heading_rad, heading_cos, heading_sin;
    bool inside;
  };
  Located located[kChunk];
  bool surface[kChunk];
  double distance_m[kChunk], incidence_rad[kChunk], likelihood[kChunk];
  WeighingSums block;
  // Every test_stride-th sample of the set (counted from 0) feeds the test:
  // a countdown, not a division a sample.
  const std::size_t stride = set.test_stride;
  std::size_t until_tested = (stride - first % stride) % stride;
  for (std::size_t chunk = first; chunk < last; chunk += kChunk) {
    const std::size_t end = std::min(last, chunk + kChunk);
    for (std::size_t i = chunk; i < end; ++i) {
      const Pose2& p = poses[i];
      Located& l = located[i - chunk];
      double c, s;
      trig.sincos(p.theta_rad, &c, &s);
      const double x = p.x_m + c * X.x_m - s * X.y_m;
      const double y = p.y_m + s * X.x_m + c * X.y_m;
      l.heading_rad = p.theta_rad + X.theta_rad;
      l.heading_cos = c * reading.mount_cos - s * reading.mount_sin;
      l.heading_sin = s * reading.mount_cos + c * reading.mount_sin;
      l.inside = cone_table_->locate(x, y, l.heading_rad, &l.place);
      if (l.inside && prefetch_) cone_table_->prefetch(l.place);
    }
    // Each sample's echo, then the likelihoods of the chunk's echoes at once.
    const std::size_t count = end - chunk;
    for (std::size_t k = 0; k < count; ++k) {
      const Located& l = located[k];
      BeamEcho echo;
      if (l.inside) cone_table_->resolve(l.place, l.heading_rad, l.heading_cos, l.heading_sin, &echo);
      surface[k] = echo.surface, distance_m[k] = echo.distance_m, incidence_rad[k] = echo.incidence_rad;
    }
    likelihood_row_.likelihoods(count, surface, distance_m, incidence_rad, likelihood);
    for (std::size_t i = chunk; i < end; ++i) {
      const std::size_t k = i - chunk;
      const bool tested = until_tested == 0;
      until_tested = tested ? stride - 1 : until_tested - 1;
      // Inside a wall or outside the building: a pose the robot cannot have.
      const double p = located[k].inside ? likelihood[k] : 0.0;
      const double prior = weights[i];
      if (tested && set.consistency_test && located[k].inside) {
        const LogLikelihoodMoments expected = likelihood_row_.moments(surface[k], distance_m[k], incidence_rad[k]);
        const Pose2& q = poses[i];
        block.tested_weight += prior, block.tested_deviation += prior * (std::log(p) - expected.mean);
        block.tested_variance += prior * expected.variance;
        block.tested_x += prior * q.x_m, block.tested_y += prior * q.y_m;
        block.tested_xx += prior * q.x_m * q.x_m, block.tested_yy += prior * q.y_m * q.y_m;
      }
      const double w = prior * p;  // Eq 5-4
      weights[i] = w;
      block.weight += w;
    }
  }
  *sums = block;
}

Weighing SonarWeigher::weigh_sonar(const SonarReading& reading, const WeighingSet& set) {
  Weighing result;
  // A sonar reads no 0 and nothing below its minimum range; such readings
  // (and NaN, infinite, or an unknown transducer) are faults, not evidence.
  if (reading.transducer < 0 || static_cast<std::size_t>(reading.transducer) >= sonars_base_.size() ||
      !std::isfinite(reading.range_m) || !(reading.range_m > 0.0) ||
      reading.range_m < sonar_model_.parameters().min_range_m) {
    result.outcome = Weighing::Outcome::kRejected;
    result.rejection = "rejected a sonar reading (NaN, 0, below the minimum range or of an unknown transducer); later ones are counted";
    return result;
  }
  ReadingGeometry geometry;
  geometry.X_sample_sonar = set.pending_motion.compose(sonars_base_[static_cast<std::size_t>(reading.transducer)]);
  geometry.mount_cos = std::cos(geometry.X_sample_sonar.theta_rad);
  geometry.mount_sin = std::sin(geometry.X_sample_sonar.theta_rad);
  // The reading's row (tens of microseconds) in a few parts on the threads.
  constexpr std::size_t kRowParts = 4;
  set.parallel.run(kRowParts, [&](std::size_t part) { likelihood_row_.set_reading(reading.range_m, part, kRowParts); });
  const std::size_t blocks = set.blocks();
  block_sums_.resize(blocks);
  set.parallel.run(blocks, [&](std::size_t b) {
    weigh_block(b * kSampleBlock, set.block_end(b), set, geometry, &block_sums_[b]);
  });
  for (const WeighingSums& b : block_sums_) result.total.add(b);
  result.outcome = Weighing::Outcome::kWeighed;
  // The weights are kept normalized (Σw = 1), so Σw·p is the reading's
  // likelihood averaged over the set before it.
  result.log_mean_likelihood = std::log(result.total.weight);
  return result;
}

}  // namespace driftlab
