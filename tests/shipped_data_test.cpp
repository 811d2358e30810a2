// SPDX-License-Identifier: Apache-2.0
// Scenarios, worlds and robots by name: the search path's order (the
// config's folder, DRIFTLAB_PATH, driftlab's own), names against paths, and
// what a name that finds nothing says.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "sim/config/config_error.h"
#include "sim/config/shipped_data.h"
#include "sim/run/scenario.h"
#include "tests/test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::read_file;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

// DRIFTLAB_PATH for one test's life.
class SearchPath {
 public:
  explicit SearchPath(const std::string& value) { ::setenv("DRIFTLAB_PATH", value.c_str(), 1); }
  ~SearchPath() { ::unsetenv("DRIFTLAB_PATH"); }
};

TEST(ShippedData, ANameIsLettersDigitsAndDashesAPathIsAnythingElse) {
  for (const char* name : {"office", "pioneer3dx", "office_global", "lab-2"}) EXPECT_TRUE(is_data_name(name)) << name;
  for (const char* path : {"", "office.yaml", "../worlds/office.yaml", "./office", "/abs", "a b", "é"}) {
    EXPECT_FALSE(is_data_name(path)) << path;
  }
  EXPECT_FALSE(is_data_name(std::string(256, 'a')));
}

TEST(ShippedData, TheConfigsFolderComesFirstThenDriftlabPathThenDriftlabsOwn) {
  TempDir dir;
  const std::string config = dir.path("config"), first = dir.path("first"), second = dir.path("second");
  // driftlab's own, when nothing else holds the name.
  EXPECT_EQ(find_data_file(DataKind::kWorld, "office", config), source_path("worlds/office.yaml"));
  EXPECT_EQ(find_data_file(DataKind::kRobot, "pioneer3dx", config), source_path("robots/pioneer3dx.urdf"));
  const SearchPath path(first + "::" + second);  // an empty entry is skipped
  dir.write("second/worlds/office.yaml", "b");
  EXPECT_EQ(find_data_file(DataKind::kWorld, "office", config), second + "/worlds/office.yaml");
  dir.write("first/worlds/office.yaml", "a");
  EXPECT_EQ(find_data_file(DataKind::kWorld, "office", config), first + "/worlds/office.yaml");
  dir.write("config/worlds/office.yaml", "c");
  EXPECT_EQ(find_data_file(DataKind::kWorld, "office", config), config + "/worlds/office.yaml");
  dir.write("config/office.yaml", "d");  // beside the config, before its worlds/
  EXPECT_EQ(find_data_file(DataKind::kWorld, "office", config), config + "/office.yaml");
  // Each kind in its own folder and extension: a world is no robot.
  EXPECT_EQ(find_data_file(DataKind::kRobot, "office", config), "");
  EXPECT_EQ(find_data_file(DataKind::kScenario, "office", first), "");
  // Listed: DRIFTLAB_PATH's folders and driftlab's own, the first one's file for a name in two.
  bool office = false, room = false;
  for (const auto& [name, file] : list_data(DataKind::kWorld)) {
    if (name == "office") {
      office = true;
      EXPECT_EQ(file, first + "/worlds/office.yaml");
    }
    if (name == "room") {
      room = true;
      EXPECT_EQ(file, source_path("worlds/room.yaml"));
    }
  }
  EXPECT_TRUE(office && room);
}

TEST(ShippedData, AScenarioNamesItsWorldAndRobotAndIsItselfAName) {
  TempDir dir;
  const std::string scenario = dir.write("mine.yaml",
                                         "name: mine\nworld: room\nrobot: pioneer3dx\nduration_s: 2\n"
                                         "commands:\n  - {at: 0.5, move: 0.5}\nestimators:\n  dead_reckoning: {}\n");
  const Scenario by_names = load_scenario(scenario);
  EXPECT_EQ(by_names.world.source_file, source_path("worlds/room.yaml"));
  EXPECT_EQ(by_names.robot.source_file, source_path("robots/pioneer3dx.urdf"));
  // A shipped scenario by its name alone, from wherever the command runs.
  const Scenario quickstart = load_scenario("quickstart");
  EXPECT_EQ(quickstart.source_file, source_path("scenarios/quickstart.yaml"));
  EXPECT_EQ(quickstart.source_text, read_file(source_path("scenarios/quickstart.yaml")));
}

TEST(ShippedData, ANameThatFindsNothingSaysWhereItLookedAndTheNearestName) {
  TempDir dir;
  const std::string scenario = dir.write("mine.yaml", "name: mine\nworld: rooom\nrobot: pioneer3dx\nduration_s: 2\n");
  try {
    load_scenario(scenario);
    FAIL() << "a world of no file loaded";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(scenario + ":2:8: world 'rooom' names no world: looked for " + dir.path("rooom.yaml") + ", " +
                                dir.path("worlds/rooom.yaml") + ", " + source_path("worlds/rooom.yaml"),
                            0),
              0u)
        << message;
    EXPECT_NE(message.find("did you mean 'room'?"), std::string::npos) << message;
  }
  EXPECT_THROW(load_scenario("no_such_scenario_anywhere"), ConfigError);
  // A path is a path: no search for one that is missing.
  EXPECT_THROW(load_scenario(dir.path("quickstart.yaml")), ConfigError);
}

}  // namespace
}  // namespace driftlab
