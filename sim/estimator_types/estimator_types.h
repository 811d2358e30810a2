// SPDX-License-Identifier: Apache-2.0
// The registry of estimator types a config may name: the built-in ones (the
// notes' estimators), `plugin`, `process` and `python`. A new type registers here.
#pragma once

#include <string>
#include <vector>

#include "sim/estimator_types/estimator_type.h"

namespace driftlab {

// Every type, in the order messages list them.
const std::vector<const EstimatorType*>& estimator_types();

// The type named `name`; null when none is.
const EstimatorType* find_estimator_type(const std::string& name);

}  // namespace driftlab
