// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/laser_log.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/config/config_error.h"
#include "sim/logs/log_text.h"

namespace driftlab {

std::vector<LaserScanRecord> read_laser_log(const std::string& path, const EstimationSetup& setup) {
  if (!setup.robot.laser) throw ConfigError({path, 0, 0}, "a laser log, but the robot's URDF has no <laser>");
  const auto beams = static_cast<std::size_t>(setup.robot.laser->beams);
  std::vector<std::string> columns = {"t_s"};
  for (std::size_t b = 0; b < beams; ++b) columns.push_back("range_" + std::to_string(b) + "_m");
  for (std::size_t b = 0; b < beams; ++b) columns.push_back("kind_" + std::to_string(b));
  const double range_max = setup.robot.laser->range_max_m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<LaserScanRecord> scans;
  for (const LogRecord& r : read_log_records(path, columns, 1 + beams)) {
    LaserScanRecord scan;
    scan.scan.t_s = r.values[0];
    scan.scan.ranges_m.resize(beams);
    for (std::size_t b = 0; b < beams; ++b) {
      const double z = r.values[1 + b];
      if (!(z >= 0.0)) throw ConfigError({path, r.line, 0}, columns[1 + b] + " must be >= 0, got " + shortest_text(z));
      // A range past the maximum is the maximum (nothing returned).
      scan.scan.ranges_m[b] = static_cast<float>(std::min(z, range_max));
    }
    if (!std::isnan(r.values[1 + beams])) {
      scan.kinds.resize(beams);
      for (std::size_t b = 0; b < beams; ++b) {
        const double k = r.values[1 + beams + b];
        if (std::isnan(k) || k != std::floor(k) || k < 0 || k > 3) {
          throw ConfigError({path, r.line, 0}, columns[1 + beams + b] + " must be a whole number from 0 to 3 (given for every beam or none)");
        }
        scan.kinds[b] = static_cast<LaserReturnKind>(static_cast<int>(k));
      }
    }
    scan.X_map_laser = {nan, nan, nan};  // where it scanned is not in a log
    scans.push_back(std::move(scan));
  }
  std::stable_sort(scans.begin(), scans.end(),
                   [](const LaserScanRecord& a, const LaserScanRecord& b) { return a.scan.t_s < b.scan.t_s; });
  return scans;
}

}  // namespace driftlab
