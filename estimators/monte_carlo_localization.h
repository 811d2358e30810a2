// Markov localization with samples (§5.1-5.2): the sampled pose (prediction,
// Eq 5-2, by the sampling motion model) plus an update by every sonar
// reading (Eq 5-3/5-4): each sample's weight is multiplied by p(s | d, φ) of
// the sonar model, with d and φ read from the map by the same cone as the
// simulator's sonar, in log space. The set is resampled (systematic, O(N))
// when its effective size falls below a fraction of N; when every weight
// underflows, the weights are reset and the count kept. It tracks from a
// known start. Global localization and kidnapped-robot recovery (mixing in
// samples from free space) are not built yet: a first w_slow/w_fast try
// let mirrored poses in a symmetric corridor take the set over.
#pragma once

#include <memory>
#include <vector>

#include "estimators/map_ray_caster.h"
#include "estimators/sampled_pose.h"
#include "estimators/sonar_beam.h"
#include "estimators/sonar_model.h"

namespace driftlab {

struct MclSettings {
  SonarModelParameters sonar_model;  // the filter's own belief about its sonars
  double cone_half_angle_rad = 0.2617993877991494;
  int rays_per_cone = 7;
  double resample_ess_fraction = 0.5;
};

class MonteCarloLocalization final : public SampledPoseEstimator {
 public:
  // `sonars_base` are the transducers' poses in base_link, in the readings' index order.
  MonteCarloLocalization(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                         OdometryCorrection correction, const Pose2& start, const SampledPoseSettings& samples,
                         RandomStream random, std::shared_ptr<const Map2D> map, std::vector<Pose2> sonars_base,
                         const MclSettings& settings);

  void on_sonar(const SonarReading& reading) override;
  // Readings after which every weight had underflowed.
  int underflows() const { return underflows_; }

 private:
  std::shared_ptr<const Map2D> map_;
  MapRayCaster caster_;
  std::vector<Pose2> sonars_base_;
  MclSettings settings_;
  SonarModel sonar_model_;
  std::vector<double> cone_offsets_;
  std::vector<double> log_weights_;
  int underflows_ = 0;
};

}  // namespace driftlab
