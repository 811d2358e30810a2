// SPDX-License-Identifier: Apache-2.0
#include "estimators/laser_field_moments.h"

#include <algorithm>
#include <cmath>

namespace driftlab {

FieldScoreMoments field_beam_score_moments(const LikelihoodField& field, double cell_m, const LaserBeamModel& sensor,
                                           double x_m, double y_m, double dir_x, double dir_y, double z_true_m,
                                           double range_min_m) {
  const LaserBeamModelParameters& p = sensor.parameters();
  const double end = p.range_max_m;
  // The hit's mass lies within 5σ of z*; a bin there is σ/4 (at least 1 mm:
  // at most 40 bins), elsewhere one cell (at most 400 bins over the range).
  const double fine = std::max(0.001, p.sigma_hit_m / 4.0), coarse = std::max({cell_m, fine, end / 400.0});
  const bool surface = std::isfinite(z_true_m) && z_true_m < end;
  const double hit_from = surface ? z_true_m - 5.0 * p.sigma_hit_m : end, hit_to = surface ? z_true_m + 5.0 * p.sigma_hit_m : end;
  double mass = 0.0, first = 0.0, second = 0.0;
  for (double a = std::max(0.0, range_min_m); a < end;) {
    const bool in_hit = a >= hit_from && a < hit_to;
    double b = a + (in_hit ? fine : coarse);
    if (!in_hit && a < hit_from) b = std::min(b, hit_from);  // no coarse bin across the hit's start
    b = std::min(b, end);
    const double m = sensor.mass_between(a, b, z_true_m);
    if (m > 0.0) {
      const double z = 0.5 * (a + b);
      const double l = field.log_likelihood(x_m + z * dir_x, y_m + z * dir_y);
      mass += m, first += m * l, second += m * l * l;
    }
    a = b;
  }
  if (!(mass > 0.0)) return {};
  const double mean = first / mass;
  return {mean, std::max(0.0, second / mass - mean * mean)};
}

}  // namespace driftlab
