// SPDX-License-Identifier: Apache-2.0
// A plugin that says it was built for another interface version.
#include "estimators/estimator_plugin.h"

namespace {
void register_nothing(driftlab::EstimatorRegistry&) {}
}  // namespace

extern "C" __attribute__((visibility("default"))) const driftlab::EstimatorPluginAbi* driftlab_estimator_plugin() {
  static const driftlab::EstimatorPluginAbi abi{driftlab::kEstimatorPluginInterfaceVersion + 998,
                                                driftlab::estimator_plugin_layout(), &register_nothing};
  return &abi;
}
