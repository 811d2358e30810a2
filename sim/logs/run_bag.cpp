// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/run_bag.h"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "sim/config/config_error.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/ros1_bag_writer.h"
#include "sim/logs/ros2_bag_writer.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

fs::path without_slash(const std::string& path) {
  fs::path p = fs::path(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

}  // namespace

RunBagFormat run_bag_format(const std::string& path) {
  const std::string ending = without_slash(path).extension().string();
  if (ending == ".bag") return RunBagFormat::kRos1;
  if (ending == ".mcap") return RunBagFormat::kRos2Mcap;
  if (ending.empty()) return RunBagFormat::kRos2Sqlite;
  throw std::invalid_argument("--bag " + path + ": a bag is NAME.bag (ROS 1), NAME.mcap (ROS 2, MCAP) or a folder NAME (ROS 2, " +
                              "rosbag2 SQLite), not a " + ending + " file");
}

bool is_driftlab_bag(const std::string& path) {
  std::error_code error;
  const fs::path target = without_slash(path);
  if (run_bag_format(path) != RunBagFormat::kRos1 && fs::is_directory(target, error)) {
    // Only what driftlab writes there: its metadata.yaml and one .db3.
    std::size_t entries = 0;
    for (fs::directory_iterator it(target, error), end; !error && it != end; it.increment(error)) {
      ++entries;
      const std::string name = it->path().filename().string();
      if (!it->is_regular_file() || (name != "metadata.yaml" && it->path().extension() != ".db3")) return false;
    }
    if (entries != 2) return false;
  } else if (!fs::is_regular_file(target, error)) {
    return false;
  }
  try {
    return open_bag(target.string())->find("/driftlab/scenario") != nullptr;
  } catch (const ConfigError&) {
    return false;
  }
}

void write_run_bag(const std::string& path, const EstimationSetup& setup, const RunResult& result) {
  const RunBagFormat format = run_bag_format(path);
  const fs::path target = without_slash(path);
  std::error_code error;
  if (fs::exists(fs::symlink_status(target, error)) && !is_driftlab_bag(target.string())) {
    throw std::runtime_error(path + " exists and is not a bag driftlab wrote: give another --bag or remove it");
  }
  const std::string partial = target.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(partial, error);
  try {
    if (format == RunBagFormat::kRos1) write_ros1_run_bag(partial, setup, result);
    if (format == RunBagFormat::kRos2Mcap) write_ros2_mcap_run_bag(partial, setup, result);
    if (format == RunBagFormat::kRos2Sqlite) write_ros2_sqlite_run_bag(partial, target.filename().string(), setup, result);
  } catch (const std::exception& e) {
    fs::remove_all(partial, error);
    throw std::runtime_error("cannot write the bag " + path + ": " + e.what());
  }
  // A folder cannot be renamed over another: the old one (a driftlab bag, checked above) goes first.
  if (format == RunBagFormat::kRos2Sqlite && fs::exists(target, error)) fs::remove_all(target, error);
  fs::rename(partial, target, error);
  if (error) {
    fs::remove_all(partial, error);
    throw std::runtime_error("cannot write the bag " + path + ": " + error.message());
  }
}

}  // namespace driftlab
