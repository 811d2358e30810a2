// SPDX-License-Identifier: Apache-2.0
// MCAP files read as bags: a run's ROS 1 bag rewritten as MCAP (the ros1
// profile, every message's bytes as the bag holds them) scores exactly as
// the bag does, and a broken file is one line naming the byte.
#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <geometry_msgs/PoseStamped.h>
#include <rosbag/view.h>

#include "sim/config/json_text.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/mcap_format.h"
#include "sim/logs/mcap_writer.h"
#include "test_support.h"

namespace driftlab {
namespace {

using testing::CommandResult;
using testing::error_of;
using testing::run_driftlab;
using testing::source_path;
using testing::TempDir;

// A ROS 1 bag's messages into MCAP files of the ros1 profile (one pass, a
// file each option): a schema a connection (its type and definition), a
// channel a topic, the bytes as they are.
void ros1_bag_to_mcap(const std::string& bag_path, const std::vector<std::pair<std::string, McapWriterOptions>>& outputs) {
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::vector<std::unique_ptr<McapWriter>> mcaps;
  std::map<std::string, std::uint16_t> channels;
  for (const auto& [path, options] : outputs) {
    mcaps.push_back(std::make_unique<McapWriter>(path, options));
    channels.clear();
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      if (channels.count(c->topic)) continue;
      const std::uint16_t schema = mcaps.back()->add_schema(c->datatype, "ros1msg", c->msg_def);
      channels[c->topic] = mcaps.back()->add_channel(c->topic, "ros1", schema, {{"md5sum", c->md5sum}});
    }
  }
  std::vector<std::uint8_t> buffer;
  for (const rosbag::MessageInstance& m : view) {
    buffer.resize(m.size());
    ros::serialization::OStream stream(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
    m.write(stream);
    for (auto& mcap : mcaps) mcap->write(channels.at(m.getTopic()), m.getTime().toNSec(), m.getTime().toNSec(), buffer.data(), buffer.size());
  }
  for (auto& mcap : mcaps) mcap->close();
}

TEST(McapBag, ARunsBagAsMcapScoresExactlyAsTheBag) {
  TempDir dir;
  const CommandResult ran =
      run_driftlab("-q run " + source_path("scenarios/quickstart.yaml") + " --set duration_s=40 --out " + dir.path("run") + " --bag " +
                   dir.path("run.bag"));
  ASSERT_EQ(ran.exit_code, 0) << ran.out;
  McapWriterOptions lz4;
  lz4.compression = "lz4";
  ros1_bag_to_mcap(dir.path("run.bag"), {{dir.path("run.mcap"), {}}, {dir.path("lz4.mcap"), lz4}});
  const CommandResult from_bag = run_driftlab("--json score " + dir.path("run.bag"));
  ASSERT_EQ(from_bag.exit_code, 0) << from_bag.out;
  for (const char* mcap : {"run.mcap", "lz4.mcap"}) {
    const CommandResult from_mcap = run_driftlab("--json score " + dir.path(mcap));
    ASSERT_EQ(from_mcap.exit_code, 0) << from_mcap.out;
    const JsonValue a = JsonValue::parse(from_bag.out)["scores"], b = JsonValue::parse(from_mcap.out)["scores"];
    ASSERT_EQ(a.size(), b.size()) << mcap;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i]["metrics"], b[i]["metrics"]) << mcap << " " << a[i]["name"];
      EXPECT_EQ(a[i]["matched"], b[i]["matched"]) << mcap;
    }
  }
  // Its topics, types and counts are the bag's.
  const auto bag = open_bag(dir.path("run.bag")), mcap = open_bag(dir.path("run.mcap"));
  ASSERT_EQ(mcap->topics().size(), bag->topics().size());
  for (std::size_t i = 0; i < bag->topics().size(); ++i) {
    EXPECT_EQ(mcap->topics()[i].name, bag->topics()[i].name);
    EXPECT_EQ(mcap->topics()[i].type, bag->topics()[i].type);
    EXPECT_EQ(mcap->topics()[i].messages, bag->topics()[i].messages) << bag->topics()[i].name;
  }
}

// A file Foxglove's own writer (@mcap/core 2.2.2) wrote: tests/data/make_foxglove_mcap.mjs.
TEST(McapBag, AFileFoxglovesWriterWroteIsReadExactly) {
  const auto bag = open_bag(source_path("tests/data/foxglove_pose.mcap"));
  ASSERT_EQ(bag->topics().size(), 1u);
  EXPECT_EQ(bag->topics()[0].name, "/pose");
  EXPECT_EQ(bag->topics()[0].type, "geometry_msgs/PoseStamped");
  EXPECT_EQ(bag->topics()[0].messages, 10u);
  const std::vector<BagMessage> messages = bag->read("/pose");
  ASSERT_EQ(messages.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    const auto& m = std::get<PoseStampedMessage>(messages[static_cast<std::size_t>(i)]);
    EXPECT_EQ(m.stamp.header_ns, 1'000'000'000 + 100'000'000ll * i);
    EXPECT_EQ(m.stamp.receive_ns, m.stamp.header_ns);
    EXPECT_EQ(m.frame_id, "map");
    EXPECT_EQ(m.pose.position.x(), 0.1 * i);
    EXPECT_EQ(m.pose.orientation.w(), 1.0);
  }
}

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string written(const TempDir& dir, const std::string& name, const std::vector<char>& bytes) {
  std::ofstream(dir.path(name), std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return dir.path(name);
}

// A small valid file: one topic of ten PoseStamped messages (ROS 1 encoded), its chunk compressed as said.
std::string small_mcap(const TempDir& dir, const std::string& name, const std::string& compression) {
  McapWriterOptions options;
  options.profile = "ros1";
  options.compression = compression;
  McapWriter mcap(dir.path(name), options);
  const std::uint16_t schema = mcap.add_schema("geometry_msgs/PoseStamped", "ros1msg", "");
  const std::uint16_t channel = mcap.add_channel("/pose", "ros1", schema);
  for (int i = 0; i < 10; ++i) {
    geometry_msgs::PoseStamped m;
    m.header.stamp.fromNSec(1'000'000'000ull + 100'000'000ull * i);
    m.pose.orientation.w = 1.0;
    m.pose.position.x = 0.1 * i;
    std::vector<std::uint8_t> buffer(ros::serialization::serializationLength(m));
    ros::serialization::OStream stream(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
    ros::serialization::serialize(stream, m);
    mcap.write(channel, m.header.stamp.toNSec(), m.header.stamp.toNSec(), buffer.data(), buffer.size());
  }
  mcap.close();
  return dir.path(name);
}

// Where `what` first occurs in `bytes`.
std::size_t find_bytes(const std::vector<char>& bytes, const std::string& what) {
  const auto at = std::search(bytes.begin(), bytes.end(), what.begin(), what.end());
  return static_cast<std::size_t>(at - bytes.begin());
}

// `driftlab score` of a broken bag: exit 2 and one line that names it.
void expect_exit_two_naming(const std::string& bag) {
  const CommandResult r = run_driftlab("score " + bag + " " + bag + " --truth-topic /pose --topic /pose");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(bag + ": "), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

TEST(McapBag, ABrokenFileIsOneLineNamingTheByte) {
  TempDir dir;
  const std::string good = small_mcap(dir, "good.mcap", "");
  const auto read_all = [](const std::string& path) { return open_bag(path)->read("/pose").size(); };
  EXPECT_EQ(read_all(good), 10u);
  EXPECT_EQ(read_all(small_mcap(dir, "zstd.mcap", "zstd")), 10u);
  const std::vector<char> bytes = bytes_of(good);
  struct Case {
    std::string name;
    std::vector<char> bytes;
    std::string words;
  };
  std::vector<Case> cases;
  std::vector<char> magic = bytes;
  magic[1] = 'X';
  cases.push_back({"magic.mcap", magic, "is not a ROS bag"});
  cases.push_back({"truncated.mcap", std::vector<char>(bytes.begin(), bytes.end() - 10), "does not end with MCAP's magic: truncated"});
  std::vector<char> crc = bytes;
  crc[find_bytes(crc, "/pose") + 40] ^= 0x01;  // a byte of the chunk's records (its first message), not of the summary
  cases.push_back({"crc.mcap", crc, "a chunk whose CRC"});
  std::vector<char> short_chunk = bytes;
  // The chunk's record length (just after its opcode, the first 0x06 after the header) made far too large.
  const std::size_t chunk = find_bytes(short_chunk, std::string("\x06", 1));
  short_chunk[chunk + 6] = 0x7f;
  cases.push_back({"length.mcap", short_chunk, "over the 1 GiB driftlab reads"});
  for (const Case& c : cases) {
    const std::string path = written(dir, c.name, c.bytes);
    const std::string error = error_of([&] { read_all(path); });
    EXPECT_NE(error.find(path + ": "), std::string::npos) << c.name << ": " << error;
    EXPECT_NE(error.find(c.words), std::string::npos) << c.name << ": " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << c.name << ": one line: " << error;
    if (c.name != "magic.mcap") {
      EXPECT_NE(error.find(": byte "), std::string::npos) << c.name << ": " << error;
    }
    expect_exit_two_naming(path);
  }
  // An lz4 chunk whose compression is named wrong, and a channel whose schema no record defines.
  std::vector<char> named = bytes_of(small_mcap(dir, "lz4.mcap", "lz4"));
  named[find_bytes(named, "lz4")] = 'x';
  EXPECT_NE(error_of([&] { read_all(written(dir, "xz4.mcap", named)); }).find("a chunk compressed with 'xz4'"), std::string::npos);
  expect_exit_two_naming(dir.path("xz4.mcap"));
  McapBytes file, header, channel, data_end, footer;
  file.raw(reinterpret_cast<const std::uint8_t*>(kMcapMagic), kMcapMagicBytes);
  header.string("ros1"), header.string("hand");
  file.record(McapOp::kHeader, header);
  channel.u16(1), channel.u16(7), channel.string("/x"), channel.string("ros1"), channel.string_map({});
  file.record(McapOp::kChannel, channel);
  data_end.u32(0);
  file.record(McapOp::kDataEnd, data_end);
  footer.u64(0), footer.u64(0), footer.u32(0);
  file.record(McapOp::kFooter, footer);
  file.raw(reinterpret_cast<const std::uint8_t*>(kMcapMagic), kMcapMagicBytes);
  const std::vector<char> hand(file.data().begin(), file.data().end());
  const std::string path = written(dir, "schema.mcap", hand);
  EXPECT_NE(error_of([&] { open_bag(path); }).find(path + ": byte 33: channel /x names schema 7, which no record before it defines"),
            std::string::npos)
      << error_of([&] { open_bag(path); });
  expect_exit_two_naming(path);
}

}  // namespace
}  // namespace driftlab
