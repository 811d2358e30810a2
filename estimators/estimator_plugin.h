// SPDX-License-Identifier: Apache-2.0
// What an estimator plugin sees of driftlab: a shared library that registers
// one or more estimator types, each built from an EstimatorContext (the robot,
// the map, the start pose, a seeded random stream; estimator_context.h) and its own `params:`
// block, read through a ParamReader with driftlab's file:line:column errors.
// A plugin includes only headers of estimators/ (Eigen, no simulator) and
// exports one entry point, DRIFTLAB_ESTIMATOR_PLUGIN(register_function).
//
// The entry point returns an EstimatorPluginAbi that driftlab checks before it
// calls anything else: the interface version and a fingerprint of the layouts
// and the C++ library both sides were compiled with. A plugin built against
// another interface is refused with a message naming both versions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/encoder_reading.h"
#include "estimators/estimator_context.h"
#include "estimators/pose_estimator.h"
#include "estimators/sonar_reading.h"
#include "estimators/wheel_odometry.h"

namespace driftlab {

// Raised whenever a type or a call crossing the plugin boundary changes.
inline constexpr std::uint32_t kEstimatorPluginInterfaceVersion = 4;  // 2: the laser; 3: the start's covariance; 4: an increment's added variance

// The estimator's `params:` block. Each call reads one key (marking it read)
// and throws driftlab's ConfigError, with the key's file, line and column,
// when the value is missing, of the wrong type or out of range; after the
// factory returns, any key it did not read is an error too. Bounds are
// inclusive.
class ParamReader {
 public:
  virtual ~ParamReader() = default;
  virtual bool has(const std::string& key) const = 0;
  virtual double number(const std::string& key, double default_value, double min, double max) = 0;
  virtual double required_number(const std::string& key, double min, double max) = 0;
  virtual std::int64_t integer(const std::string& key, std::int64_t default_value, std::int64_t min,
                               std::int64_t max) = 0;
  virtual bool boolean(const std::string& key, bool default_value) = 0;
  // One of `allowed` (any string when `allowed` is empty).
  virtual std::string string(const std::string& key, const std::string& default_value,
                             const std::vector<std::string>& allowed = {}) = 0;
  // A nested map (an empty one when absent); it lives as long as this reader.
  virtual ParamReader& map(const std::string& key) = 0;
  // An error at this key, for a check the reads above cannot express.
  [[noreturn]] virtual void fail(const std::string& key, const std::string& message) const = 0;
};

// Builds one estimator. It may throw (a ConfigError from the reader, or any
// std::exception for a refusal of its own): the config is then refused.
using EstimatorFactory = std::function<std::unique_ptr<PoseEstimator>(const EstimatorContext&, ParamReader&)>;

class EstimatorRegistry {
 public:
  virtual ~EstimatorRegistry() = default;
  // `type` is what a config's `estimator:` names (letters, digits, '_').
  virtual void add(const std::string& type, EstimatorFactory factory) = 0;
};

// A fingerprint of what both sides must agree on: the sizes of the types that
// cross the boundary and the C++ library's ABI.
constexpr std::uint64_t estimator_plugin_layout() {
  std::uint64_t h = 1469598103934665603ull;
  const std::uint64_t parts[] = {
      sizeof(EstimatorContext), sizeof(SonarRing2D), sizeof(Pose2), sizeof(EncoderReading), sizeof(SonarReading),
      sizeof(OdometryIncrement), sizeof(DiffDriveGeometry), sizeof(LaserGeometry), sizeof(LaserScan), sizeof(std::string), sizeof(EstimatorFactory),
      sizeof(std::shared_ptr<const Map2D>), sizeof(RandomStream), sizeof(Eigen::Matrix3d),
#if defined(_GLIBCXX_USE_CXX11_ABI)
      static_cast<std::uint64_t>(_GLIBCXX_USE_CXX11_ABI) + 100,
#endif
#if defined(__GXX_ABI_VERSION)
      static_cast<std::uint64_t>(__GXX_ABI_VERSION),
#endif
  };
  for (const std::uint64_t part : parts) h = (h ^ part) * 1099511628211ull;
  return h;
}

// What the entry point returns: plain C data, read before anything else.
struct EstimatorPluginAbi {
  std::uint32_t interface_version;
  std::uint64_t layout;
  void (*register_types)(EstimatorRegistry& registry);
};

}  // namespace driftlab

// The entry point's name, and the macro that defines it:
//   DRIFTLAB_ESTIMATOR_PLUGIN(register_my_types)
// with void register_my_types(driftlab::EstimatorRegistry&).
// The name stays the same across interface versions, so that driftlab can
// tell a plugin of another version by its EstimatorPluginAbi, whose first
// member is always the version.
#define DRIFTLAB_ESTIMATOR_PLUGIN_ENTRY "driftlab_estimator_plugin"
#define DRIFTLAB_ESTIMATOR_PLUGIN(register_function)                                                   \
  extern "C" __attribute__((visibility("default"))) const driftlab::EstimatorPluginAbi*                \
  driftlab_estimator_plugin() {                                                                           \
    static const driftlab::EstimatorPluginAbi abi{driftlab::kEstimatorPluginInterfaceVersion,         \
                                                   driftlab::estimator_plugin_layout(), &register_function}; \
    return &abi;                                                                                       \
  }
