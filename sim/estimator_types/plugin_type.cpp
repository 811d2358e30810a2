// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/plugin_type.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "sim/external/checked_estimator.h"
#include "sim/external/estimator_call_watch.h"
#include "sim/external/plugin_library.h"

namespace driftlab {

namespace {

std::string plugin_label(const std::string& name, const PluginTypeSettings& settings) {
  return "estimator '" + name + "' (plugin type " + settings.type + ")";
}

// The library is loaded here and the type looked up in it; its params are
// checked once the setup is complete (check_plugin).
PluginTypeSettings read_plugin(YamlMap& entry, const EstimatorReading&) {
  PluginTypeSettings settings;
  const std::string& source = entry.file();
  settings.library = std::filesystem::absolute(resolve_config_path(source, entry.required_string("library"))).string();
  settings.timeout_s = entry.number("timeout_s", settings.timeout_s, {1e-3, 3600.0, false});
  const PluginLibrary* library = nullptr;
  try {
    // Its constructors run here: watched, as every call into it is.
    const WatchedCall watched("plugin library '" + settings.library + "'", "its loading", settings.timeout_s, std::nan(""));
    library = &load_plugin_library(settings.library);
  } catch (const std::runtime_error& e) {
    entry.fail("library", "'" + settings.library + "' " + e.what());
  }
  settings.type = entry.required_string("estimator");
  if (!library->types.count(settings.type)) {
    std::string known;
    for (const std::string& name : library->type_names()) known += (known.empty() ? "'" : ", '") + name + "'";
    entry.fail("estimator", "'" + settings.type + "' is not a type the library registers (it registers " + known + ")");
  }
  settings.params.file = source;
  settings.params.field = entry.field("params");
  if (entry.has("params")) settings.params.node = entry.map("params").node();
  return settings;
}

// A plugin's estimator from its factory; what the factory throws, other than
// a ConfigError from its params, is `refusal`'s to report.
template <typename Refusal>
std::unique_ptr<PoseEstimator> build_plugin(const EstimatorContext& context, const PluginTypeSettings& settings,
                                            Refusal&& refusal) {
  const PluginLibrary& library = load_plugin_library(settings.library);
  YamlParamReader params(settings.params.map());
  std::unique_ptr<PoseEstimator> estimator;
  try {
    const WatchedCall watched(plugin_label(context.name, settings), "its factory", settings.timeout_s, std::nan(""));
    estimator = library.types.at(settings.type)(context, params);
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

// Builds the estimator once and drops it, so that a bad or unknown parameter
// is refused (ConfigError at its key) when the config is read, not when a run starts.
void check_plugin(const EstimatorConfig& config, const EstimatorSetupFacts& facts, YamlMap) {
  const PluginTypeSettings& settings = *config.settings_as<PluginTypeSettings>();
  const YamlMap params = settings.params.map();
  build_plugin(facts.context(), settings, [&](const std::string& why) {
    params.fail("", "refused by " + plugin_label(config.name, settings) + ": " + why);
  });
}

std::unique_ptr<PoseEstimator> make_plugin(const EstimatorContext& context, const PluginTypeSettings& settings) {
  const std::string label = plugin_label(context.name, settings);
  std::unique_ptr<PoseEstimator> plugin =
      build_plugin(context, settings, [&](const std::string& why) -> void { throw EstimatorFailure(label + ": " + why); });
  return std::make_unique<CheckedEstimator>(context.name, label, std::move(plugin), settings.timeout_s);
}

}  // namespace

const EstimatorType& plugin_estimator_type() {
  static const EstimatorType type = [] {
    EstimatorType t = typed_estimator_type("plugin", read_plugin, make_plugin);
    t.localizes = EstimatorType::Localizes::kWhenSaid;
    t.needs_map = true;
    t.check = check_plugin;
    return t;
  }();
  return type;
}

}  // namespace driftlab
