// SPDX-License-Identifier: Apache-2.0
// Fuzzes the command line's values: each line of the input (at most sixteen)
// is "FLAG VALUE" for --seeds, --grid, --shard or --set, parsed as driftlab
// sweep parses them, and the plan they make is sized (check_size) as before
// a sweep starts. Each value must parse or be refused with one ConfigError
// line naming its flag; the seeds a plan holds must survive their own text
// (seeds_text, as sweep.json keeps them); nothing may crash, hang or wrap.
#include <sstream>

#include "sim/config/scenario_overrides.h"
#include "sim/sweep/sweep_plan.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

// A ConfigError must be one line that starts with the flag it is about.
void check_refusal(const driftlab::ConfigError& e, const std::string& flag) {
  const std::string message = e.what();
  if (message.find('\n') != std::string::npos || message.rfind(flag, 0) != 0) {
    driftlab::fuzz::abort_on_unexpected(flag, message.c_str());
  }
}

template <typename Parse>
void parse_or_refuse(const std::string& flag, Parse&& parse) {
  try {
    parse();
  } catch (const driftlab::ConfigError& e) {
    check_refusal(e, flag);
  } catch (const std::exception& e) {
    driftlab::fuzz::abort_on_unexpected(flag, e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  SweepPlan plan;
  plan.seeds = {1};
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  int count = 0;
  for (std::string line; std::getline(lines, line) && count < 16; ++count) {
    const auto space = line.find(' ');
    const std::string flag = line.substr(0, space), value = space == std::string::npos ? "" : line.substr(space + 1);
    if (flag == "--seeds") {
      parse_or_refuse(flag, [&] {
        plan.seeds = parse_seeds(value, flag);
        if (parse_seeds(plan.seeds_text(), flag) != plan.seeds) {
          fuzz::abort_on_unexpected(flag, ("the seeds do not survive their text " + plan.seeds_text()).c_str());
        }
      });
    } else if (flag == "--grid") {
      parse_or_refuse(flag, [&] { plan.grid.push_back(parse_grid_axis(value, flag)); });
    } else if (flag == "--shard") {
      parse_or_refuse(flag, [&] {
        const auto [k, n] = parse_shard(value, flag);
        if (k < 1 || k > n) fuzz::abort_on_unexpected(flag, "a shard outside 1..N was accepted");
        plan.shard_index = k, plan.shard_count = n;
      });
    } else if (flag == "--set") {
      parse_or_refuse(flag, [&] { plan.sets.push_back(parse_override(value, flag)); });
    }
  }
  try {
    plan.check_size();
    // Within the bounds the counts are exact: no wrap.
    if (plan.combination_count() > kMostCombinations || plan.run_count() > kMostSweepRuns) {
      fuzz::abort_on_unexpected("--grid", "check_size let an oversized plan through");
    }
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    if (message.find('\n') != std::string::npos || (message.rfind("--grid", 0) != 0 && message.rfind("--seeds", 0) != 0)) {
      fuzz::abort_on_unexpected("--grid", message.c_str());
    }
  }
  return 0;
}
