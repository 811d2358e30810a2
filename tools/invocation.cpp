// SPDX-License-Identifier: Apache-2.0
#include "tools/invocation.h"

#include <filesystem>

#include "sim/config/json_text.h"

namespace driftlab {

namespace {

std::vector<std::string>& remembered() {
  static std::vector<std::string> argv;
  return argv;
}

std::string json_list(const std::vector<std::string>& words) {
  std::string text = "[";
  for (std::size_t i = 0; i < words.size(); ++i) text += (i ? ", " : "") + json_string(words[i]);
  return text + "]";
}

}  // namespace

void remember_invocation(int argc, char** argv) { remembered().assign(argv, argv + argc); }

std::string invocation_json(const std::vector<std::string>& overrides) {
  std::error_code error;
  const std::string here = std::filesystem::current_path(error).string();
  return "{\n  \"argv\": " + json_list(remembered()) + ",\n  \"working_directory\": " + json_string(here) +
         ",\n  \"overrides\": " + json_list(overrides) + "\n}\n";
}

}  // namespace driftlab
