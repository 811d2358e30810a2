// SPDX-License-Identifier: Apache-2.0
// `type: plugin`: an estimator type that a shared library registers
// (estimators/estimator_plugin.h), made from its EstimatorContext and its
// `params:` behind a CheckedEstimator.
#pragma once

#include <string>

#include "sim/estimator_types/estimator_type.h"
#include "sim/external/yaml_param_reader.h"

namespace driftlab {

struct PluginTypeSettings {
  std::string library;  // absolute
  std::string type;     // `estimator:`, a type the library registers
  ParamsBlock params;
};

const EstimatorType& plugin_estimator_type();

}  // namespace driftlab
