// SPDX-License-Identifier: Apache-2.0
#include "sim/session/estimator_factory.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "estimators/dead_reckoning.h"
#include "estimators/gaussian_pose.h"
#include "estimators/monte_carlo_localization.h"
#include "estimators/random_stream.h"
#include "estimators/sampled_pose.h"
#include "sim/config/available_cores.h"
#include "sim/config/config_error.h"
#include "sim/external/checked_estimator.h"
#include "sim/external/plugin_library.h"
#include "sim/external/yaml_param_reader.h"
#include "sim/model/world_map.h"

namespace driftlab {

namespace {

std::string plugin_label(const EstimatorConfig& config) {
  return "estimator '" + config.name + "' (plugin type " + config.plugin_type + ")";
}

// A plugin's estimator from its factory; what the factory throws, other than
// a ConfigError from its params, is `refusal`'s to report.
template <typename Refusal>
std::unique_ptr<PoseEstimator> build_plugin(const EstimatorConfig& config, const EstimatorContext& context,
                                            Refusal&& refusal) {
  const PluginLibrary& library = load_plugin_library(config.plugin_library);
  YamlParamReader params(config.params_map());
  std::unique_ptr<PoseEstimator> estimator;
  try {
    estimator = library.types.at(config.plugin_type)(context, params);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    refusal(std::string("its factory threw: ") + e.what());
  } catch (...) {
    refusal("its factory threw a non-standard exception");
  }
  params.finish();
  if (!estimator) refusal("its factory returned no estimator");
  return estimator;
}

std::unique_ptr<PoseEstimator> make_process_estimator(const EstimatorConfig& config, const EstimatorContext& context) {
  ProcessEstimatorSettings settings = config.process;
  // `import driftlab_estimator` works in every program driftlab starts.
  const char* existing = std::getenv("PYTHONPATH");
  settings.environment.push_back(
      {"PYTHONPATH", python_client_directory() + (existing && *existing ? ":" + std::string(existing) : "")});
  return std::make_unique<ProcessEstimator>(context, settings, config.params_map());
}

}  // namespace

EstimatorContext estimator_context(const EstimationSetup& setup, const std::string& name,
                                   std::shared_ptr<const Map2D> map) {
  EstimatorContext context;
  context.name = name;
  context.geometry = setup.odometry_geometry();
  for (const SonarMount& mount : setup.robot.sonars) {
    const Eigen::Isometry3d& X = mount.X_base_sonar;
    context.sonars.X_base_sonar.push_back(
        {X.translation().x(), X.translation().y(), std::atan2(X.linear()(1, 0), X.linear()(0, 0))});
  }
  context.sonars.max_range_m = setup.sonar.model.max_range_m;
  context.sonars.min_range_m = setup.sonar.model.min_range_m;
  context.sonars.cone_half_angle_rad = setup.sonar.cone_half_angle_rad;
  context.sonars.fires = setup.sonar.enabled && !setup.robot.sonars.empty();
  context.laser = laser_geometry(setup.robot, setup.laser);
  context.map = std::move(map);
  context.X_map_base_start = setup.X_map_base_start;
  context.seed = setup.seed;
  return context;
}

void check_plugin_params(const EstimationSetup& setup) {
  std::shared_ptr<const Map2D> map;
  for (const EstimatorConfig& config : setup.estimators) {
    if (config.type != EstimatorConfig::Type::kPlugin) continue;
    if (!map && !setup.world.source_file.empty()) map = std::make_shared<const Map2D>(build_map(setup.world));
    const YamlMap params = config.params_map();
    build_plugin(config, estimator_context(setup, config.name, map),
                 [&](const std::string& why) { params.fail("", "refused by " + plugin_label(config) + ": " + why); });
  }
}

std::vector<std::unique_ptr<PoseEstimator>> make_estimators(const EstimationSetup& setup) {
  std::vector<std::unique_ptr<PoseEstimator>> estimators;
  const DiffDriveGeometry nominal = setup.odometry_geometry();
  std::shared_ptr<const Map2D> map;  // built once, for the estimators that read the map
  const auto shared_map = [&] {
    if (!map && !setup.world.source_file.empty()) map = std::make_shared<const Map2D>(build_map(setup.world));
    return map;
  };
  for (const EstimatorConfig& config : setup.estimators) {
    switch (config.type) {
      case EstimatorConfig::Type::kDeadReckoning:
        estimators.push_back(std::make_unique<DeadReckoning>(config.name, nominal, setup.X_map_base_start,
                                                             config.integration, config.correction));
        break;
      case EstimatorConfig::Type::kGaussian:
        estimators.push_back(std::make_unique<GaussianPoseEstimator>(
            config.name, nominal, config.error_model, config.correction, GaussianPose{setup.X_map_base_start, setup.start_covariance}));
        break;
      case EstimatorConfig::Type::kSamples: {
        auto samples = std::make_unique<SampledPoseEstimator>(config.name, nominal, config.error_model, config.correction,
                                                              setup.X_map_base_start, config.samples,
                                                              RandomStream(setup.seed, "estimator/" + config.name));
        if (!setup.start_covariance.isZero()) samples->spread_start(setup.start_covariance);
        estimators.push_back(std::move(samples));
        break;
      }
      case EstimatorConfig::Type::kMcl:
        try {
          MclSettings mcl_settings = config.mcl;
          if (mcl_settings.threads == 0) mcl_settings.threads = std::min(8, available_cores());
          auto mcl = std::make_unique<MonteCarloLocalization>(
              config.name, nominal, config.error_model, config.correction, setup.X_map_base_start, config.samples,
              RandomStream(setup.seed, "estimator/" + config.name), shared_map(),
              estimator_context(setup, config.name, nullptr).sonars.X_base_sonar, mcl_settings,
              laser_geometry(setup.robot, setup.laser));
          // A global start spreads over the free space; a known one by the start's covariance, if any.
          if (!config.mcl.global && !setup.start_covariance.isZero()) mcl->spread_start(setup.start_covariance);
          estimators.push_back(std::move(mcl));
        } catch (const std::invalid_argument& e) {
          // A map too large to check at load (estimation_setup.cpp) is checked here.
          throw ConfigError(config.where, "estimators." + config.name + ": " + e.what());
        }
        break;
      case EstimatorConfig::Type::kPlugin: {
        const std::string label = plugin_label(config);
        std::unique_ptr<PoseEstimator> plugin = build_plugin(
            config, estimator_context(setup, config.name, shared_map()),
            [&](const std::string& why) -> void { throw EstimatorFailure(label + ": " + why); });
        estimators.push_back(std::make_unique<CheckedEstimator>(config.name, label, std::move(plugin)));
        break;
      }
      case EstimatorConfig::Type::kProcess: {
        std::unique_ptr<PoseEstimator> process =
            make_process_estimator(config, estimator_context(setup, config.name, shared_map()));
        const std::string label = "estimator '" + config.name + "' (process)";
        estimators.push_back(std::make_unique<CheckedEstimator>(config.name, label, std::move(process)));
        break;
      }
    }
  }
  return estimators;
}

}  // namespace driftlab
