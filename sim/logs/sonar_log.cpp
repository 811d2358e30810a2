// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/sonar_log.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/config/config_error.h"
#include "sim/logs/log_text.h"

namespace driftlab {

std::vector<SonarRecord> read_sonar_log(const std::string& path, const EstimationSetup& setup) {
  return sonar_log_from_records(read_log_records(path, {"t_s", "transducer", "range_m", "max_range", "kind"}, 3), setup,
                                {path, ""});
}

std::vector<SonarRecord> sonar_log_from_records(const std::vector<LogRecord>& log, const EstimationSetup& setup,
                                                const LogSource& source) {
  std::vector<SonarRecord> records;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const LogRecord& r : log) {
    const std::vector<double>& v = r.values;
    SonarRecord record;
    record.reading.t_s = v[0];
    if (setup.robot.sonars.empty()) throw ConfigError(source.at(r.line), source.prefix(r.line) + "a sonar reading, but the robot has no sonars");
    if (v[1] != std::floor(v[1]) || v[1] < 0 || v[1] >= static_cast<double>(setup.robot.sonars.size())) {
      throw ConfigError(source.at(r.line), source.prefix(r.line) + "transducer must be a whole number from 0 to " +
                                               std::to_string(setup.robot.sonars.size() - 1) + " (the robot's sonars)");
    }
    record.reading.transducer = static_cast<int>(v[1]);
    record.reading.range_m = v[2];
    record.reading.max_range = std::isnan(v[3]) ? v[2] >= setup.sonar.model.max_range_m : v[3] != 0.0;
    record.kind = record.reading.max_range ? SonarReturnKind::kMaxRange : SonarReturnKind::kDirect;
    if (!std::isnan(v[4])) {
      if (v[4] != std::floor(v[4]) || v[4] < 0 || v[4] > static_cast<double>(SonarReturnKind::kMaxRange)) {
        throw ConfigError(source.at(r.line), source.prefix(r.line) + "kind must be a whole number from 0 to 4");
      }
      record.kind = static_cast<SonarReturnKind>(static_cast<int>(v[4]));
    }
    record.X_map_sonar = {nan, nan, nan};  // where it fired is not in a log
    records.push_back(record);
  }
  std::stable_sort(records.begin(), records.end(),
                   [](const SonarRecord& a, const SonarRecord& b) { return a.reading.t_s < b.reading.t_s; });
  return records;
}

}  // namespace driftlab
