// SPDX-License-Identifier: Apache-2.0
// `type: process`: another program, in any language, over the pipe protocol
// (sim/external/process_estimator.h), behind a CheckedEstimator.
#pragma once

#include "sim/estimator_types/estimator_type.h"
#include "sim/external/process_estimator.h"
#include "sim/external/yaml_param_reader.h"

namespace driftlab {

struct ProcessTypeSettings {
  ProcessEstimatorSettings process;
  ParamsBlock params;
};

const EstimatorType& process_estimator_type();

}  // namespace driftlab
