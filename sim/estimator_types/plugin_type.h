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
  // Each call's time limit (and the library's load's, and its factory's):
  // a call that runs past it ends the run as an error naming the call, which
  // the process that watches this one (`driftlab run`'s, a sweep's) enforces.
  double timeout_s = 60.0;
};

const EstimatorType& plugin_estimator_type();

}  // namespace driftlab
