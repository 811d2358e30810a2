// SPDX-License-Identifier: Apache-2.0
// Text made safe for an XML 1.0 attribute or element (the JUnit reports):
// the five markup characters escaped, and the control characters XML 1.0
// forbids even escaped (all below 0x20 but tab, line feed and carriage
// return) replaced by U+FFFD, so that an estimator's hostile message cannot
// break the report a CI server parses.
#pragma once

#include <string>

namespace driftlab {

std::string xml_escape(const std::string& text);

}  // namespace driftlab
