// SPDX-License-Identifier: Apache-2.0
// How a localization filter scores a laser scan at a pose: the sum over a
// subset of its beams of each beam's log-likelihood, by one of the two
// models AMCL offers:
//  - the likelihood field (likelihood_field.h): a table read a beam at the
//    beam's endpoint; max-range readings carry no endpoint and are left out;
//  - the beam model (laser_beam_model.h): a ray cast a beam in the map for
//    z*, then log p(z | z*) of the four-part mixture, max-range readings
//    included.
// Beams are subsampled evenly, at most max_beams of them (AMCL's
// laser_max_beams): neighbouring beams are not independent, and the sum of
// all of them makes the filter overconfident.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "estimators/laser_beam_model.h"
#include "estimators/laser_field_moments.h"
#include "estimators/laser_model_settings.h"
#include "estimators/laser_scan.h"
#include "estimators/likelihood_field.h"
#include "estimators/likelihood_field_batch.h"
#include "estimators/map2d.h"
#include "estimators/map_ray_caster.h"

namespace driftlab {

class LaserLikelihood {
 public:
  // `geometry` must be present; `settings.beam.range_max_m` is taken from it.
  // std::invalid_argument for bad settings or a map the field cannot cover.
  LaserLikelihood(const Map2D& map, const LaserGeometry& geometry, const LaserModelSettings& settings);

  // Takes a scan: picks its beams (finite, at or above the minimum range;
  // for the field, below the maximum) and lays them out in the scanner's
  // frame. False when the scan does not match the geometry (a wrong beam count).
  bool set_scan(const LaserScan& scan);
  std::size_t beams_used() const { return beams_.size(); }
  // Σ log p over the used beams for the scanner at (x, y) heading θ in the
  // map frame (c = cos θ, s = sin θ). Thread-safe between set_scan calls.
  double log_likelihood(double x_m, double y_m, double c, double s) const;
  // The same at each of `poses`, into sums[i]: the field's by its batch
  // (likelihood_field_batch.h), the same bits as one pose at a time.
  void log_likelihoods(const ScannerPoses& poses, double* sums) const;
  // Field model only: the mean and variance log_likelihood(x, y, c, s)
  // would have over scans that `sensor` reads at that pose, each used beam
  // cast in the map for its z* (laser_field_moments.h).
  FieldScoreMoments field_score_moments(double x_m, double y_m, double c, double s, const LaserBeamModel& sensor) const;
  // The vector path the field's batch takes: the best this processor has,
  // unless set (std::invalid_argument for one it lacks).
  void use_simd_path(SimdPath path);
  SimdPath simd_path() const { return simd_path_; }
  const LaserModelSettings& settings() const { return settings_; }
  const LikelihoodField* field() const { return field_.get(); }

 private:
  struct Beam {
    double u_m, v_m;      // the endpoint in the scanner's frame: range·(cos a, sin a)
    double cos_a, sin_a;  // the beam's direction there
    double range_m;
  };
  LaserGeometry geometry_;
  LaserModelSettings settings_;
  LaserBeamModel model_;
  std::unique_ptr<LikelihoodField> field_;  // the field model's
  MapRayCaster caster_;                     // the beam model's z*, and the field's moments'
  double field_cell_m_ = 0.0;
  std::vector<Beam> beams_;
  std::vector<double> beam_u_m_, beam_v_m_;  // beams_' endpoints, for the batch
  SimdPath simd_path_ = best_simd_path();
};

}  // namespace driftlab
