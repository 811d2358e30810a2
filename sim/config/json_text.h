// SPDX-License-Identifier: Apache-2.0
// The pieces of JSON text the run and sweep folders are written with.
#pragma once

#include <string>

namespace driftlab {

// %.10g, or null for NaN and infinities (JSON has neither).
std::string json_number(double value);
// A quoted string with ", \ and control characters escaped.
std::string json_string(const std::string& text);

}  // namespace driftlab
