// SPDX-License-Identifier: Apache-2.0
#include "sim/config/build_info.h"

namespace driftlab {

const char* driftlab_version() { return DRIFTLAB_VERSION; }

std::string driftlab_version_line() {
  return std::string("driftlab ") + driftlab_version() + " (revision " + driftlab_revision() + ")";
}

}  // namespace driftlab
