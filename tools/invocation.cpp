// SPDX-License-Identifier: Apache-2.0
#include "tools/invocation.h"

#include <filesystem>

#include "sim/config/build_info.h"
#include "sim/config/json_text.h"

namespace driftlab {

namespace {

std::vector<std::string>& remembered() {
  static std::vector<std::string> argv;
  return argv;
}

}  // namespace

void remember_invocation(int argc, char** argv) { remembered().assign(argv, argv + argc); }

std::string invocation_json(const std::vector<std::string>& overrides) {
  std::error_code error;
  const JsonValue invocation = {{"argv", remembered()},
                                {"working_directory", std::filesystem::current_path(error).string()},
                                {"overrides", overrides},
                                {"driftlab_version", driftlab_version()},
                                {"driftlab_revision", driftlab_revision()}};
  return json_document(invocation);
}

}  // namespace driftlab
