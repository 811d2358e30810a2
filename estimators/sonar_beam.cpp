#include "estimators/sonar_beam.h"

namespace driftlab {

BeamEcho cone_echo(const std::vector<RayHit>& rays, double reflection_limit_rad) {
  BeamEcho direct, any;
  for (const RayHit& ray : rays) {
    if (!ray.hit) continue;
    if (!any.surface || ray.distance_m < any.distance_m) any = {true, ray.distance_m, ray.incidence_rad};
    if (ray.incidence_rad <= reflection_limit_rad && (!direct.surface || ray.distance_m < direct.distance_m)) {
      direct = {true, ray.distance_m, ray.incidence_rad};
    }
  }
  return direct.surface ? direct : any;
}

std::vector<double> cone_ray_offsets(double half_angle_rad, int count) {
  if (count <= 1) return {0.0};
  std::vector<double> offsets;
  for (int i = 0; i < count; ++i) offsets.push_back(-half_angle_rad + 2.0 * half_angle_rad * i / (count - 1));
  return offsets;
}

}  // namespace driftlab
