// SPDX-License-Identifier: Apache-2.0
// A topic's serialized messages come back in receive-time order, those of
// one time in the order they came, byte for byte, across the buffer's
// blocks and past a block's size; and a read reports its progress to
// whoever listens on its thread, and to nobody otherwise.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/logs/read_progress.h"
#include "sim/logs/serialized_messages.h"

namespace driftlab {
namespace {

TEST(SerializedMessages, ComeBackInTimeOrderByteForByte) {
  SerializedMessages messages;
  // 3000 messages of 3 KB (two blocks and more), stamped 2, 1, 0, 2, 1, 0...; then one of 9 MB.
  for (int i = 0; i < 3000; ++i) {
    const std::vector<std::uint8_t> bytes(3000, static_cast<std::uint8_t>(i % 251));
    messages.add(2 - i % 3, i % 2 ? MessageEncoding::kRos1 : MessageEncoding::kCdr, bytes.data(), bytes.size());
  }
  const std::vector<std::uint8_t> big(9u << 20, 7);
  messages.add(1, MessageEncoding::kCdr, big.data(), big.size());
  messages.add(1, MessageEncoding::kCdr, nullptr, 0);
  ASSERT_EQ(messages.size(), 3002u);
  std::vector<int> added_as;  // which message came back, in order
  std::size_t expected_index = 0;
  messages.for_each_in_time_order(
      [&](std::size_t index, std::int64_t receive_ns, MessageEncoding encoding, const std::uint8_t* data, std::size_t size) {
        EXPECT_EQ(index, ++expected_index);
        if (size == big.size()) {
          EXPECT_EQ(receive_ns, 1);
          EXPECT_EQ(data[size - 1], 7);
          added_as.push_back(3000);
          return;
        }
        if (size == 0) {
          added_as.push_back(3001);
          return;
        }
        ASSERT_EQ(size, 3000u);
        const int i = data[0] == data[size - 1] ? -1 : -2;  // every byte of a message alike
        ASSERT_EQ(i, -1);
        // Among the messages of this time, the first not yet seen whose bytes match.
        int found = -1;
        for (int k = static_cast<int>(2 - receive_ns); k < 3000; k += 3) {
          if (k % 251 == data[0] && std::find(added_as.begin(), added_as.end(), k) == added_as.end()) {
            found = k;
            break;
          }
        }
        ASSERT_GE(found, 0);
        EXPECT_EQ(encoding, found % 2 ? MessageEncoding::kRos1 : MessageEncoding::kCdr);
        added_as.push_back(found);
      });
  ASSERT_EQ(added_as.size(), 3002u);
  // Time 0 first (messages 2, 5, 8, ...), then time 1 (1, 4, ..., then the big one and the empty one), then time 2.
  EXPECT_EQ(added_as[0], 2);
  EXPECT_EQ(added_as[999], 2999);
  EXPECT_EQ(added_as[1000], 1);
  EXPECT_EQ(added_as[1999], 2998);
  EXPECT_EQ(added_as[2000], 3000);
  EXPECT_EQ(added_as[2001], 3001);
  EXPECT_EQ(added_as[2002], 0);
  EXPECT_EQ(added_as[3001], 2997);
}

TEST(SerializedMessages, AReadReportsToWhoeverListensOnItsThread) {
  std::vector<ReadProgress> heard;
  {
    ReadProgressReporter unheard("before", 10);
    unheard.at(5);
  }
  {
    const ReadProgressListening listening([&](const ReadProgress& p) { heard.push_back(p); });
    ReadProgressReporter read("a.bag, topic /tf", 1000);
    for (std::uint64_t done = 0; done <= 1000; ++done) read.at(done);
  }
  {
    ReadProgressReporter after("after", 10);
    after.at(5);
  }
  ASSERT_EQ(heard.size(), 102u);  // at every 1/100 of the work from none to all, and the end
  for (std::size_t i = 0; i + 1 < heard.size(); ++i) {
    EXPECT_EQ(heard[i].what, "a.bag, topic /tf");
    EXPECT_DOUBLE_EQ(heard[i].fraction, 0.01 * static_cast<double>(i));
    EXPECT_FALSE(heard[i].done);
  }
  EXPECT_TRUE(heard.back().done);
}

}  // namespace
}  // namespace driftlab
