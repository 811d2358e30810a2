// SPDX-License-Identifier: Apache-2.0
// Fuzzes the sweep folder reader (`driftlab merge`, `compare` and `sweep
// --resume` read folders a user hands them): the input is sweep.json, a line
// "---", then sweep.csv.
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/sweep/sweep_folder.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n---\n");
  const std::string json = input.substr(0, split);
  const std::string csv = split == std::string::npos ? std::string() : input.substr(split + 5);
  const std::string json_path =
      fuzz::write_input("sweep/sweep.json", reinterpret_cast<const std::uint8_t*>(json.data()), json.size());
  fuzz::write_input("sweep/sweep.csv", reinterpret_cast<const std::uint8_t*>(csv.data()), csv.size());
  const std::string folder = std::filesystem::path(json_path).parent_path().string();
  fuzz::expect_accept_or_config_error(json_path, [&] { read_sweep_folder(folder); });
  return 0;
}
