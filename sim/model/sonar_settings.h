// SPDX-License-Identifier: Apache-2.0
// The robot's sonar ring as a scenario or replay config describes it: when the
// transducers fire, how wide each cone is and how many rays sample it, and the
// physics of the echo (the sonar model's parameters, §5.4). The simulator's
// sonar ring fires by it; a localization filter starts its own model from it.
#pragma once

#include "estimators/sonar_model.h"

namespace driftlab {

struct SonarSettings {
  bool enabled = false;
  double slot_s = 0.04;
  double cone_half_angle_rad = 0.2617993877991494;  // 15°
  int rays_per_cone = 7;
  // The simulated sonar's physics; its uniform share is 0 by default, since
  // that share is a modelling device against over-confidence, not physics.
  SonarModelParameters model = [] {
    SonarModelParameters p;
    p.uniform_weight = 0.0;
    p.min_range_m = 0.15;  // a Polaroid 6500's blanking
    return p;
  }();
};

}  // namespace driftlab
