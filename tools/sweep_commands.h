// SPDX-License-Identifier: Apache-2.0
// driftlab sweep, merge and compare: the command-line side of sim/sweep_*.
#pragma once

#include <string>
#include <vector>

namespace driftlab {

struct SweepCommandOptions {
  std::string scenario_file;
  std::string seeds;  // empty: expect_sweep.seeds, else 1..10
  std::vector<std::string> sets;
  std::vector<std::string> grid;
  int workers = 0;    // 0: every core
  std::string shard;  // "K/N", empty for the whole sweep
  std::string out_dir;
  std::string junit_file;
  bool check = false;
  bool resume = false;
  bool restart = false;
  bool allow_large = false;  // run even when the cost estimate is over its limits
  bool quiet = false;  // no table (the bench)
};

// Exit codes: 0 done (and with --check every expect_sweep bound held), 1 a
// run ended in an error or (with --check) a bound was missed, 2 bad input.
int sweep_command(const SweepCommandOptions& options);
int merge_command(const std::vector<std::string>& shard_dirs, std::string out_dir, const std::string& junit_file,
                  bool check);
int compare_command(const std::string& a, const std::string& b);

}  // namespace driftlab
