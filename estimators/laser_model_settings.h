// SPDX-License-Identifier: Apache-2.0
// A laser filter's settings: which of AMCL's two models weighs a scan
// (laser_likelihood.h), how many beams of it, the filter's own belief about
// the laser, and the likelihood field's grid (likelihood_field.h).
#pragma once

#include "estimators/laser_beam_model.h"

namespace driftlab {

struct LikelihoodFieldSettings {
  double cell_m = 0.05;
  double max_distance_m = 2.0;  // AMCL's laser_likelihood_max_dist
  double margin_m = 2.05;       // the field reaches this far past the map's bounds: max_distance and a cell is exact
};

struct LaserModelSettings {
  enum class Model { kLikelihoodField, kBeam };
  Model model = Model::kLikelihoodField;
  int max_beams = 30;
  // The filter's own belief about its laser; σ broader than the sensor's and
  // a larger random share keep it from overconfidence (AMCL's defaults: σ
  // 0.2 m, z_hit 0.95, z_rand 0.05 for the field).
  LaserBeamModelParameters beam = [] {
    LaserBeamModelParameters p;
    p.sigma_hit_m = 0.2;
    p.z_hit = 0.85, p.z_short = 0.05, p.z_max = 0.05, p.z_rand = 0.05;
    return p;
  }();
  LikelihoodFieldSettings field;
};

}  // namespace driftlab
