// SPDX-License-Identifier: Apache-2.0
// `driftlab bench`'s figures for estimators driftlab did not build: what the
// plugin boundary costs (the built-in Gaussian pose against the same code as a
// plugin, on quickstart), the pipe protocol's throughput to a minimal C++
// client and to the Python client module, and office_global with the Python
// EKF example.
#pragma once

namespace driftlab {

void print_external_estimator_bench(int repeats);

}  // namespace driftlab
