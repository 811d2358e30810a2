// SPDX-License-Identifier: Apache-2.0
// A shared library that is not an estimator plugin: it has no entry point.
extern "C" int driftlab_test_not_a_plugin() { return 42; }
