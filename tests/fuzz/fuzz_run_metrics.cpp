// SPDX-License-Identifier: Apache-2.0
// Fuzzes the reader of a run folder's metrics.json (`driftlab compare A B`
// reads the two folders it is handed): the input is both folders' file.
#include <string>

#include "sim/sweep/sweep_compare.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string a = fuzz::write_input("compare/a/metrics.json", data, size);
  fuzz::write_input("compare/b/metrics.json", data, size);
  const std::string folder = fuzz::scratch_folder() + "/compare";
  fuzz::expect_accept_or_config_error(a, [&] { compare_folders(folder + "/a", folder + "/b").report(); });
  return 0;
}
