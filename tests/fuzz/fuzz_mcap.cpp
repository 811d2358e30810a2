// SPDX-License-Identifier: Apache-2.0
// Fuzzes the MCAP reader: the bytes as an .mcap file, every topic of a kind
// driftlab reads decoded. Its corpus holds files of each chunk compression
// and one that Foxglove's writer wrote.
#include "sim/logs/bag_reader.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("logs/input.mcap", data, size);
  fuzz::expect_accept_or_config_error(path, [&] {
    std::unique_ptr<BagReader> bag = open_bag(path);
    for (const BagTopic& topic : bag->topics()) {
      if (is_readable_bag_type(topic.type)) bag->read(topic.name);
    }
  });
  return 0;
}
