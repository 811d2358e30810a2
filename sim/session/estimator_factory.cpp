// SPDX-License-Identifier: Apache-2.0
#include "sim/session/estimator_factory.h"

#include <cmath>
#include <stdexcept>

#include "estimators/planar_pose.h"
#include "sim/config/config_error.h"
#include "sim/model/world_map.h"

namespace driftlab {

EstimatorContext estimator_context(const EstimationSetup& setup, const std::string& name,
                                   std::shared_ptr<const Map2D> map) {
  EstimatorContext context;
  context.name = name;
  context.geometry = setup.odometry_geometry();
  for (const SonarMount& mount : setup.robot.sonars) context.sonars.X_base_sonar.push_back(planar(mount.X_base_sonar));
  context.sonars.max_range_m = setup.sonar.model.max_range_m;
  context.sonars.min_range_m = setup.sonar.model.min_range_m;
  context.sonars.cone_half_angle_rad = setup.sonar.cone_half_angle_rad;
  context.sonars.fires = setup.sonar.enabled && !setup.robot.sonars.empty();
  context.laser = laser_geometry(setup.robot, setup.laser);
  context.map = std::move(map);
  context.X_map_base_start = setup.X_map_base_start;
  context.start_covariance = setup.start_covariance;
  context.seed = setup.seed;
  return context;
}

std::vector<std::unique_ptr<PoseEstimator>> make_estimators(const EstimationSetup& setup) {
  std::vector<std::unique_ptr<PoseEstimator>> estimators;
  std::shared_ptr<const Map2D> map;  // built once, for the estimators that read the map
  for (const EstimatorConfig& config : setup.estimators) {
    if (config.type->needs_map && !map && !setup.world.source_file.empty()) {
      map = std::make_shared<const Map2D>(build_map(setup.world));
    }
    try {
      estimators.push_back(config.type->make(estimator_context(setup, config.name, config.type->needs_map ? map : nullptr), config));
    } catch (const std::invalid_argument& e) {
      // What the reader could not check at load (a map too large to lay out then) is refused here.
      throw ConfigError(config.where, "estimators." + config.name + ": " + e.what());
    } catch (const ConfigError& e) {
      // A value an override set (a program refusing --set estimators.NAME.params.gate=3)
      // is named by that override, the last to set the field or a map above it.
      for (auto o = setup.override_origins.rbegin(); o != setup.override_origins.rend(); ++o) {
        const std::string& field = e.message();
        if (field.rfind(o->first, 0) == 0 && field.size() > o->first.size() &&
            (field[o->first.size()] == ' ' || field[o->first.size()] == '.')) {
          throw ConfigError({setup.source_file + ", " + o->second, 0, 0}, e.message());
        }
      }
      throw;
    }
  }
  return estimators;
}

}  // namespace driftlab
