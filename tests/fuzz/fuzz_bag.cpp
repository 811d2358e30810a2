// SPDX-License-Identifier: Apache-2.0
// Fuzzes the bag readers: the same bytes as a ROS 1 bag and as a ROS 2
// SQLite file (open_bag tells them apart by their first bytes), every topic
// of a kind driftlab reads decoded.
#include "sim/logs/bag_reader.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  for (const char* name : {"logs/input.bag", "logs/input.db3"}) {
    const std::string path = fuzz::write_input(name, data, size);
    fuzz::expect_accept_or_config_error(path, [&] {
      std::unique_ptr<BagReader> bag = open_bag(path);
      for (const BagTopic& topic : bag->topics()) {
        if (is_readable_bag_type(topic.type)) bag->read(topic.name);
      }
    });
  }
  return 0;
}
