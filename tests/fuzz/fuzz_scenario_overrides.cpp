// SPDX-License-Identifier: Apache-2.0
// Fuzzes the --set path: each line of the input (at most eight) is one
// KEY=VALUE override of the quickstart scenario, VALUE any YAML (aliases,
// nesting, huge numbers, wrong types). A bad override must be one ConfigError
// line, from the override's parser or from the scenario's loader, never a
// crash, a hang or an unbounded copy.
#include <fstream>
#include <sstream>

#include "sim/config/scenario_overrides.h"
#include "sim/run/scenario.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  static const std::string path = [] {
    std::ifstream in(std::string(DRIFTLAB_SOURCE_DIR) + "/scenarios/quickstart.yaml", std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return fuzz::write_input("scenarios/quickstart.yaml", reinterpret_cast<const std::uint8_t*>(text.data()),
                             text.size());
  }();
  std::vector<ScenarioOverride> overrides;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line) && overrides.size() < 8;) {
    try {
      overrides.push_back(parse_override(line, "--set"));
    } catch (const ConfigError& e) {
      if (std::string(e.what()).find('\n') != std::string::npos) fuzz::abort_on_unexpected(path, e.what());
    } catch (const std::exception& e) {
      fuzz::abort_on_unexpected(path, e.what());
    }
  }
  fuzz::expect_accept_or_config_error(path, [&] { load_scenario(path, {}, overrides); });
  return 0;
}
