// SPDX-License-Identifier: Apache-2.0
// A plugin library whose constructor ends the process that loads it, exit(0):
// driftlab must say so and fail, not exit 0 with nothing written.
#include <cstdlib>

#include "estimators/estimator_plugin.h"

namespace {

void register_types(driftlab::EstimatorRegistry&) {}

[[maybe_unused]] const int kEndsOnLoad = (std::exit(0), 0);

}  // namespace

DRIFTLAB_ESTIMATOR_PLUGIN(register_types)
