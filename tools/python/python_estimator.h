// SPDX-License-Identifier: Apache-2.0
// An estimator written in Python (a driftlab_estimator.Estimator subclass, or
// any callable that takes the hello and returns an object with its methods),
// called in-process: the same hello a program over the pipe reads (built by
// the pipe protocol's own writer, then parsed by the client's Hello), the
// same calls, the same answers, with the interpreter's lock taken only for
// each call. An exception in it ends the run with an EstimatorFailure naming
// the estimator, the call and its time, whose log is the Python traceback;
// the exception itself waits in take_python_error() for the module to chain.
#pragma once

#include <memory>
#include <string>

#include <pybind11/pybind11.h>

#include "estimators/estimator_context.h"
#include "estimators/pose_estimator.h"
#include "sim/config/yaml_reader.h"

namespace driftlab {

// A Python object that may be copied and destroyed without the interpreter's
// lock held (scenarios are copied freely, in threads that hold no lock): the
// object's last owner takes the lock to let it go.
using SharedPyObject = std::shared_ptr<pybind11::object>;
SharedPyObject share_py_object(pybind11::object object);

// Made behind a CheckedEstimator (finite poses, covariances that are
// covariances). `params` is the entry's `params:` (a refused one is a
// ConfigError at its key); `label` names it in messages:
// "estimator 'mine' (python my_filter.MyFilter)"; a call that runs past
// `call_limit_s` in a sweep's worker is stopped as its run's error (the
// coordinator watches). Needs the lock.
std::unique_ptr<PoseEstimator> make_python_estimator(const EstimatorContext& context, const pybind11::object& factory,
                                                     const YamlMap& params, const std::string& label, double call_limit_s);

// The Python exception that ended the last failed run (None when there is
// none), taken: the module raises its error from it. Needs the lock.
pybind11::object take_python_error();
// Keeps `error` (the one in flight, fetched) for take_python_error().
void keep_python_error(pybind11::object error);

}  // namespace driftlab
