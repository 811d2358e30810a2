// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_beam.h"

namespace driftlab {

BeamEcho cone_echo(const std::vector<RayHit>& rays, double reflection_limit_rad, std::size_t* returning) {
  BeamEcho direct, any;
  std::size_t direct_index = 0, any_index = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const RayHit& ray = rays[k];
    if (!ray.hit) continue;
    if (!any.surface || ray.distance_m < any.distance_m) {
      any = {true, ray.distance_m, ray.incidence_rad, ray.normal_rad};
      any_index = k;
    }
    if (ray.incidence_rad <= reflection_limit_rad && (!direct.surface || ray.distance_m < direct.distance_m)) {
      direct = {true, ray.distance_m, ray.incidence_rad, ray.normal_rad};
      direct_index = k;
    }
  }
  if (returning) *returning = direct.surface ? direct_index : any_index;
  return direct.surface ? direct : any;
}

std::vector<double> cone_ray_offsets(double half_angle_rad, int count) {
  if (count <= 1) return {0.0};
  std::vector<double> offsets;
  for (int i = 0; i < count; ++i) offsets.push_back(-half_angle_rad + 2.0 * half_angle_rad * i / (count - 1));
  return offsets;
}

}  // namespace driftlab
