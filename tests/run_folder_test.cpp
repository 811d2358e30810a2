// SPDX-License-Identifier: Apache-2.0
// Run folders: streamed as the run goes or written from memory, the same
// bytes; what a streaming run keeps; nothing left that looks finished when a
// run is stopped; non-finite estimates fail the run.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <limits>
#include <sstream>

#include "sim/session/expectations.h"
#include "sim/session/run_folder.h"
#include "sim/session/estimation_session.h"
#include "sim/run/resident_memory.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "tests/test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::read_file;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;
namespace fs = std::filesystem;

// corridor_tracking has every kind of output: a Gaussian pose (a covariance
// file), two mcl filters and the sonar ring.
Scenario short_corridor_tracking() {
  return load_scenario(source_path("scenarios/corridor_tracking.yaml"), {}, {parse_override("duration_s=12", "--set")});
}

// metrics.json less its wall-time lines, which differ from run to run.
std::string without_wall_time(const std::string& json) {
  std::string out;
  std::size_t begin = 0;
  while (begin < json.size()) {
    const std::size_t end = json.find('\n', begin);
    const std::string line = json.substr(begin, end - begin + 1);
    if (line.find("wall_time_s") == std::string::npos && line.find("real_time_factor") == std::string::npos) out += line;
    begin = end == std::string::npos ? json.size() : end + 1;
  }
  return out;
}

TEST(RunFolder, StreamedAsTheRunGoesItHoldsTheBytesWrittenFromMemory) {
  const Scenario scenario = short_corridor_tracking();
  TempDir dir;
  const RunResult kept = run_scenario(scenario);
  write_run_folder(dir.path("memory"), scenario, kept, check_expectations(scenario.expectations, kept));

  RunFolderWriter writer(dir.path("streamed"));
  RunOptions options;
  options.recording.folder = &writer;
  options.recording.keep_last = 7;
  const RunResult streamed = run_scenario(scenario, options);
  writer.finish(scenario, streamed, check_expectations(scenario.expectations, streamed));

  EXPECT_EQ(streamed.trajectory_hash, kept.trajectory_hash);
  EXPECT_EQ(streamed.records, kept.records);
  EXPECT_EQ(kept.records, kept.truth.size());
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path("memory"))) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    ASSERT_TRUE(fs::exists(dir.path("streamed/" + name)));
    if (name == "metrics.json") {
      EXPECT_EQ(without_wall_time(read_file(dir.path("streamed/" + name))), without_wall_time(read_file(entry.path())));
    } else if (name.rfind("snapshot", 0) != 0) {  // the trail of 7 records is shorter
      EXPECT_EQ(read_file(dir.path("streamed/" + name)), read_file(entry.path()));
    }
    ++files;
  }
  EXPECT_EQ(files, static_cast<std::size_t>(std::distance(fs::directory_iterator(dir.path("streamed")), {})));
  EXPECT_GE(files, 10u);  // truth, 3 tum, 1 cov, csv, sonar, map, scenario, metrics, snapshot
  EXPECT_TRUE(fs::exists(dir.path("memory/gaussian.cov")));
  EXPECT_TRUE(fs::exists(dir.path("memory/sonar.csv")));
}

TEST(RunFolder, AStreamingRunKeepsOnlyItsLastRecordsAndScoresThemAll) {
  const Scenario scenario = short_corridor_tracking();
  const RunResult kept = run_scenario(scenario);
  RunOptions options;
  options.recording.keep_last = 10;
  const RunResult tail = run_scenario(scenario, options);
  ASSERT_GT(kept.records, 100u);
  EXPECT_EQ(tail.records, kept.records);
  EXPECT_GE(tail.truth.size(), 10u);
  EXPECT_LE(tail.truth.size(), 20u);
  EXPECT_LE(tail.sonar.size(), 20u);
  EXPECT_EQ(tail.truth.back().t_s, kept.truth.back().t_s);
  for (std::size_t i = 0; i < kept.estimates.size(); ++i) {
    EXPECT_LE(tail.estimates[i].trajectory.size(), 20u);
    const auto a = kept.estimates[i].metrics.named_values(), b = tail.estimates[i].metrics.named_values();
    for (std::size_t j = 0; j < a.size(); ++j) {
      if (std::isnan(a[j].second)) {
        EXPECT_TRUE(std::isnan(b[j].second)) << a[j].first;
      } else {
        EXPECT_EQ(a[j].second, b[j].second) << kept.estimates[i].name << "." << a[j].first;
      }
    }
  }
}

TEST(RunFolder, AWriterGoneBeforeItFinishedLeavesNothing) {
  TempDir dir;
  {
    RunFolderWriter writer(dir.path("run"));
    writer.begin_trajectories({"a"}, {false});
    const Pose2 truth{1, 2, 3};
    writer.write_sample(0.0, &truth, {RecordedEstimate{truth, std::nullopt, std::nan(""), 0, std::nullopt}});
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), {}), 0);
}

TEST(RunFolder, AKilledRunLeavesNoFolderThatLooksFinished) {
  TempDir dir;
  // Quickstart's lap for a day of simulated time, killed after two seconds of wall time.
  const std::string command = "timeout -s KILL 2 " DRIFTLAB_EXE " run " + source_path("scenarios/quickstart.yaml") +
                              " --set duration_s=86400 --out " + dir.path("run") + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 128 + SIGKILL) << "the run finished within a second";
  EXPECT_FALSE(fs::exists(dir.path("run")));
  std::size_t partial = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    // The writer's lock file stays too, no longer locked: the next writer takes it.
    if (entry.path().filename() == ".run.driftlab-lock") continue;
    EXPECT_NE(entry.path().filename().string().find("run.partial-"), std::string::npos) << entry.path();
    EXPECT_FALSE(fs::exists(entry.path() / "metrics.json"));
    ++partial;
  }
  EXPECT_EQ(partial, 1u);  // the streamed trajectory files so far, under a name no tool reads as a run
}

// An estimator whose estimate goes NaN after its second record.
class FailingEstimator : public PoseEstimator {
 public:
  const std::string& name() const override { return name_; }
  void on_encoder(const EncoderReading&) override {}
  void on_odometry(double, const OdometryIncrement&) override {}
  Pose2 pose_map_base() const override {
    return ++calls_ > 2 ? Pose2{std::numeric_limits<double>::quiet_NaN(), 0, 0} : Pose2{};
  }

 private:
  std::string name_ = "failing";
  mutable int calls_ = 0;
};

TEST(EstimationSession, CountsRecordsWithANonFiniteEstimateAndFailsTheRun) {
  std::vector<std::unique_ptr<PoseEstimator>> estimators;
  estimators.push_back(std::make_unique<FailingEstimator>());
  const EstimationSetup setup;
  EstimationSession session(setup, std::move(estimators), true);
  const Pose2 truth{};
  for (int i = 0; i < 5; ++i) session.record(0.1 * i, &truth);
  RunResult result = session.finish();
  EXPECT_EQ(result.estimates[0].name, "failing");
  EXPECT_EQ(result.records, 5u);
  EXPECT_EQ(result.non_finite_records, 3u);
  EXPECT_FALSE(run_passed(result, {}));
  result.non_finite_records = 0;
  EXPECT_TRUE(run_passed(result, {}));
}

// An estimator whose answers are finite and absurd: 1e308 m east, 1e40 m south.
class FarEstimator : public PoseEstimator {
 public:
  const std::string& name() const override { return name_; }
  void on_encoder(const EncoderReading&) override {}
  void on_odometry(double, const OdometryIncrement&) override {}
  Pose2 pose_map_base() const override { return {1e308, -1e40, 3.0}; }
  std::optional<Eigen::Matrix3d> covariance_map() const override { return Eigen::Matrix3d::Identity() * 1e300; }

 private:
  std::string name_ = "far";
};

std::size_t fields(const std::string& line, char separator) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), separator)) + 1;
}

TEST(RunFolder, AnAbsurdButFiniteEstimateIsWrittenWholeEveryRowItsFieldsAndItsNewline) {
  TempDir dir;
  Scenario setup = load_scenario(source_path("scenarios/quickstart.yaml"));
  setup.estimators.clear();  // the one below instead
  setup.expectations = {};
  {
    RunFolderWriter writer(dir.path("run"));
    RecordOptions options;
    options.folder = &writer;
    std::vector<std::unique_ptr<PoseEstimator>> estimators;
    estimators.push_back(std::make_unique<FarEstimator>());
    EstimationSession session(setup, std::move(estimators), true, options);
    const Pose2 truth{1.0, 2.0, 0.5};
    for (int i = 0; i < 3; ++i) session.record(0.1 * i, &truth);
    const RunResult result = session.finish();
    EXPECT_GT(result.estimates[0].metrics.ate_rmse_m, 1e307);  // scored as it is: the worst there is
    writer.finish(setup, result, check_expectations(setup.expectations, result));
  }
  std::istringstream csv(read_file(dir.path("run/trajectory.csv")));
  std::string header, line;
  std::getline(csv, header);
  std::size_t rows = 0;
  for (; std::getline(csv, line); ++rows) {
    ASSERT_EQ(fields(line, ','), fields(header, ',')) << line.substr(0, 200);
    std::istringstream cells(line);
    std::string t, x, y, theta, far_x, far_y;
    std::getline(cells, t, ','), std::getline(cells, x, ','), std::getline(cells, y, ','), std::getline(cells, theta, ',');
    std::getline(cells, far_x, ','), std::getline(cells, far_y, ',');
    EXPECT_EQ(std::strtod(far_x.c_str(), nullptr), 1e308);
    EXPECT_EQ(std::strtod(far_y.c_str(), nullptr), -1e40);
  }
  EXPECT_EQ(rows, 3u);
  std::istringstream tum(read_file(dir.path("run/far.tum")));
  std::size_t poses = 0;
  for (; std::getline(tum, line);) {
    if (line.rfind("#", 0) == 0) continue;
    ASSERT_EQ(fields(line, ' '), 8u) << line.substr(0, 200);
    EXPECT_EQ(std::strtod(line.substr(line.find(' ') + 1).c_str(), nullptr), 1e308);
    ++poses;
  }
  EXPECT_EQ(poses, 3u);
}

TEST(EstimationSession, ATruthThatIsNotFiniteEndsTheRunAsAnError) {
  // The physics diverged: nothing can be scored against it, and it is no result.
  std::vector<std::unique_ptr<PoseEstimator>> estimators;
  estimators.push_back(std::make_unique<FarEstimator>());
  const EstimationSetup setup;
  EstimationSession session(setup, std::move(estimators), true);
  const Pose2 truth{};
  session.record(0.0, &truth);
  const Pose2 diverged{std::nan(""), 0.0, 0.0};
  EXPECT_THROW(session.record(0.1, &diverged), std::runtime_error);
}

TEST(MemoryExpectation, JudgesTheGrowthFromTheFirstSampleAfterSettlingToThePeak) {
  MemoryExpectation bound;
  bound.after_s = 3600;
  bound.max_growth = 0.05;
  // Start-up growth before 3600 s does not count; 100 -> 104.9 MB after it does.
  const std::vector<MemorySample> flat = {{0, 20}, {1800, 90}, {3600, 100}, {5400, 104.9}, {7200, 101}};
  const MemoryOutcome held = check_memory(bound, flat);
  EXPECT_TRUE(held.passed);
  EXPECT_EQ(held.base_mb, 100);
  EXPECT_EQ(held.peak_mb, 104.9);
  EXPECT_NEAR(held.growth, 0.049, 1e-12);
  const MemoryOutcome grew = check_memory(bound, {{3600, 100}, {5400, 103}, {7200, 105.5}});
  EXPECT_FALSE(grew.passed);
  EXPECT_NE(grew.describe().find("+5.5%"), std::string::npos) << grew.describe();
  const MemoryOutcome stopped_early = check_memory(bound, {{0, 20}, {1800, 90}});
  EXPECT_FALSE(stopped_early.passed);
  EXPECT_NE(stopped_early.describe().find("no resident-memory sample at or after 3600 s"), std::string::npos);
}

}  // namespace
}  // namespace driftlab
