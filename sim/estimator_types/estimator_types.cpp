// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/estimator_types.h"

#include "sim/estimator_types/dead_reckoning_type.h"
#include "sim/estimator_types/gaussian_type.h"
#include "sim/estimator_types/mcl_type.h"
#include "sim/estimator_types/plugin_type.h"
#include "sim/estimator_types/process_type.h"
#include "sim/estimator_types/python_type.h"
#include "sim/estimator_types/samples_type.h"

namespace driftlab {

const std::vector<const EstimatorType*>& estimator_types() {
  static const std::vector<const EstimatorType*> kTypes = {
      &dead_reckoning_estimator_type(), &gaussian_estimator_type(), &samples_estimator_type(),
      &mcl_estimator_type(),            &plugin_estimator_type(),   &process_estimator_type(),
      &python_estimator_type(),
  };
  return kTypes;
}

const EstimatorType* find_estimator_type(const std::string& name) {
  for (const EstimatorType* type : estimator_types()) {
    if (type->name == name) return type;
  }
  return nullptr;
}

}  // namespace driftlab
