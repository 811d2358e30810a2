// SPDX-License-Identifier: Apache-2.0
// `type: python`: an estimator written as a Python class (a subclass of
// driftlab_estimator.Estimator), named by its module and class:
//   estimators: {mine: {type: python, module: my_filter, class: MyFilter, params: {...}}}
// The module is imported from the config's folder (or PYTHONPATH). The
// command line runs the class over the pipe protocol, in a python3 of its own
// (`python3 -m driftlab_estimator my_filter:MyFilter`, behind a
// CheckedEstimator as `type: process` is); the Python module `driftlab`
// runs the same class in its own interpreter, in-process, through the maker
// it sets here. One class, one hello, one set of calls either way.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "sim/estimator_types/estimator_type.h"
#include "sim/external/process_estimator.h"
#include "sim/external/yaml_param_reader.h"

namespace driftlab {

struct PythonTypeSettings {
  std::string module;      // an importable module name: my_filter, labs.filters.ekf
  std::string class_name;  // the class (or any callable taking the hello) in it
  std::string folder;      // the config's folder, absolute: put first on the module path
  std::string python = "python3";  // the interpreter the command line starts
  ProcessEstimatorSettings process;  // its timeouts (timeout_s, hello_timeout_s)
  ParamsBlock params;
};

const EstimatorType& python_estimator_type();

// Makes `type: python` estimators in-process (the Python module sets it when
// imported); empty (the default): they run over the pipe.
using PythonEstimatorMaker =
    std::function<std::unique_ptr<PoseEstimator>(const EstimatorContext& context, const PythonTypeSettings& settings)>;
void set_python_estimator_maker(PythonEstimatorMaker maker);

}  // namespace driftlab
