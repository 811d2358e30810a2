#include "estimators/monte_carlo_localization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace driftlab {

MonteCarloLocalization::MonteCarloLocalization(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                                               OdometryCorrection correction, const Pose2& start,
                                               const SampledPoseSettings& samples, RandomStream random,
                                               std::shared_ptr<const Map2D> map, std::vector<Pose2> sonars_base,
                                               const MclSettings& settings)
    : SampledPoseEstimator(std::move(name), geometry, model, correction, start, samples, std::move(random)),
      map_(std::move(map)),
      caster_(*map_),
      sonars_base_(std::move(sonars_base)),
      settings_(settings),
      sonar_model_(settings.sonar_model),
      cone_offsets_(cone_ray_offsets(settings.cone_half_angle_rad, settings.rays_per_cone)) {}

void MonteCarloLocalization::on_sonar(const SonarReading& reading) {
  if (reading.transducer < 0 || static_cast<std::size_t>(reading.transducer) >= sonars_base_.size() ||
      !std::isfinite(reading.range_m)) {
    return;
  }
  if (motion_pending()) move_samples(/*refresh=*/false);  // the set at the reading's time; refreshed below
  SampleSet& set = mutable_samples();
  const std::size_t n = set.size();
  const Pose2& mount = sonars_base_[static_cast<std::size_t>(reading.transducer)];
  const double range = sonar_model_.parameters().max_range_m;
  log_weights_.resize(n);
  std::vector<RayHit> hits(cone_offsets_.size());
  double weight_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) weight_sum += set.weights()[i];
  for (std::size_t i = 0; i < n; ++i) {
    const Pose2 X_map_sonar = set.poses()[i].compose(mount);
    for (std::size_t k = 0; k < cone_offsets_.size(); ++k) {
      hits[k] = caster_.cast({X_map_sonar.x_m, X_map_sonar.y_m}, X_map_sonar.theta_rad + cone_offsets_[k], range);
    }
    const BeamEcho echo = cone_echo(hits, sonar_model_.parameters().reflection_limit_rad);
    const double d = echo.surface ? echo.distance_m : std::numeric_limits<double>::infinity();
    const double likelihood = sonar_model_.likelihood(reading.range_m, d, echo.surface ? echo.incidence_rad : 0.0);
    log_weights_[i] = std::log(set.weights()[i] / weight_sum) + std::log(likelihood);  // Eq 5-4, in logs
  }
  const double top = *std::max_element(log_weights_.begin(), log_weights_.end());
  auto& weights = set.mutable_weights();
  if (!std::isfinite(top)) {
    // Every weight underflowed: keep the poses, forget the weights.
    ++underflows_;
    std::fill(weights.begin(), weights.end(), 1.0 / static_cast<double>(n));
  } else {
    for (std::size_t i = 0; i < n; ++i) weights[i] = std::exp(log_weights_[i] - top);
    set.normalize();
  }
  if (set.effective_sample_size() < settings_.resample_ess_fraction * static_cast<double>(n)) {
    set = set.resample_systematic(random());
  }
  refresh_estimate();
}

}  // namespace driftlab
