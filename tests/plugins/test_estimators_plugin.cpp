// SPDX-License-Identifier: Apache-2.0
// Estimators that misbehave on purpose, and one that reads every kind of
// parameter, for the plugin tests (external_estimators_test.cpp).
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "estimators/estimator_plugin.h"

namespace {

using driftlab::EstimatorContext;
using driftlab::ParamReader;
using driftlab::Pose2;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Stays at the start pose; what it does wrong is set by its subclass or params.
class Still : public driftlab::PoseEstimator {
 public:
  Still(const EstimatorContext& context, ParamReader& params)
      : name_(context.name), pose_(context.X_map_base_start) {
    with_covariance_ = params.boolean("with_covariance", false);
    gain_ = params.number("gain", 0.5, 0.0, 1.0);
    count_ = params.integer("count", 3, 1, 10);
    mode_ = params.string("mode", "a", {"a", "b"});
    ParamReader& nested = params.map("nested");
    nested.number("depth_m", 1.0, 0.0, 10.0);
    if (params.has("must_be_even") && params.integer("must_be_even", 0, 0, 100) % 2 != 0) {
      params.fail("must_be_even", "must be even");
    }
  }
  const std::string& name() const override { return name_; }
  void on_encoder(const driftlab::EncoderReading& reading) override { t_s_ = reading.t_s; }
  void on_odometry(double t_s, const driftlab::OdometryIncrement&) override { t_s_ = t_s; }
  Pose2 pose_map_base() const override { return pose_; }
  std::optional<Eigen::Matrix3d> covariance_map() const override {
    if (!with_covariance_) return std::nullopt;
    return Eigen::Matrix3d::Identity() * 0.01;
  }
  std::string diagnostics() const override { return "still: mode " + mode_ + "\n"; }

 protected:
  std::string name_;
  Pose2 pose_;
  double t_s_ = 0.0;
  bool with_covariance_ = false;
  double gain_ = 0.5;
  std::int64_t count_ = 3;
  std::string mode_;
};

class ThrowsOnSonar final : public Still {
 public:
  using Still::Still;
  void on_sonar(const driftlab::SonarReading&) override { throw std::runtime_error("sonar refused on purpose"); }
};

class NanPose final : public Still {
 public:
  using Still::Still;
  Pose2 pose_map_base() const override {
    return t_s_ > 2.0 ? Pose2{std::nan(""), 0.0, 0.0} : pose_;
  }
};

class NonPsd final : public Still {
 public:
  using Still::Still;
  std::optional<Eigen::Matrix3d> covariance_map() const override {
    return Eigen::Vector3d(0.01, -0.5, 0.01).asDiagonal().toDenseMatrix();
  }
};

// Ends or stops its process on purpose, where `in` says (its factory, its
// first encoder reading, a sonar reading after 1 s): `fault` exit (exit(0)),
// quick_exit (_exit(0)), segfault, abort, spin (a busy loop), sleep (forever)
// or none (behaves: a run beside the faulty ones).
void commit_fault(const std::string& fault) {
  if (fault == "none") return;
  if (fault == "exit") std::exit(0);
  if (fault == "quick_exit") ::_exit(0);
  if (fault == "segfault") std::raise(SIGSEGV);
  if (fault == "abort") std::abort();
  volatile bool forever = true;
  while (forever) {
    if (fault == "sleep") ::sleep(1);
  }
  std::abort();
}

class Faulty final : public Still {
 public:
  Faulty(const EstimatorContext& context, ParamReader& params)
      : Still(context, params),
        fault_(params.string("fault", "exit", {"exit", "quick_exit", "segfault", "abort", "spin", "sleep", "none"})),
        in_(params.string("in", "sonar", {"factory", "encoder", "sonar"})) {
    // Its factory runs when the config is read (once, to check its params) and again for the run.
    if (in_ == "factory") commit_fault(fault_);
  }
  void on_encoder(const driftlab::EncoderReading& reading) override {
    Still::on_encoder(reading);
    if (in_ == "encoder") commit_fault(fault_);
  }
  void on_sonar(const driftlab::SonarReading& reading) override {
    if (in_ == "sonar" && reading.t_s > 1.0) commit_fault(fault_);
  }

 private:
  std::string fault_, in_;
};

// A random walk from its own stream: deterministic for a seed.
class RandomWalk final : public driftlab::PoseEstimator {
 public:
  RandomWalk(const EstimatorContext& context, ParamReader& params)
      : name_(context.name), pose_(context.X_map_base_start), stream_(context.random_stream()),
        step_m_(params.number("step_m", 0.001, 0.0, 1.0)) {}
  const std::string& name() const override { return name_; }
  void on_encoder(const driftlab::EncoderReading&) override { pose_.x_m += stream_.normal(0.0, step_m_); }
  void on_odometry(double, const driftlab::OdometryIncrement&) override { pose_.x_m += stream_.normal(0.0, step_m_); }
  Pose2 pose_map_base() const override { return pose_; }

 private:
  std::string name_;
  Pose2 pose_;
  driftlab::RandomStream stream_;
  double step_m_;
};

template <typename T>
driftlab::EstimatorFactory factory() {
  return [](const EstimatorContext& context, ParamReader& params) -> std::unique_ptr<driftlab::PoseEstimator> {
    return std::make_unique<T>(context, params);
  };
}

void register_types(driftlab::EstimatorRegistry& registry) {
  registry.add("still", factory<Still>());
  registry.add("throws_on_sonar", factory<ThrowsOnSonar>());
  registry.add("nan_pose", factory<NanPose>());
  registry.add("non_psd", factory<NonPsd>());
  registry.add("random_walk", factory<RandomWalk>());
  registry.add("faulty", factory<Faulty>());
  registry.add("needs_map", [](const EstimatorContext& context, ParamReader& params) -> std::unique_ptr<driftlab::PoseEstimator> {
    if (!context.map) throw std::invalid_argument("needs a map (the config names no world)");
    return std::make_unique<Still>(context, params);
  });
}

}  // namespace

DRIFTLAB_ESTIMATOR_PLUGIN(register_types)
