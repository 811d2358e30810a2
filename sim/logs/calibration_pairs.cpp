// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/calibration_pairs.h"

#include <cmath>
#include <sstream>

#include "sim/config/config_error.h"
#include "sim/logs/log_text.h"

namespace driftlab {

std::vector<CalibrationPair> read_calibration_pairs(const std::string& path) {
  std::vector<CalibrationPair> pairs;
  for_each_content_line(path, [&](int number, const std::string& content) {
    std::istringstream fields(content);
    CalibrationPair pair;
    std::string rest;
    if (!(fields >> pair.encoder >> pair.measured) || (fields >> rest) || !std::isfinite(pair.encoder) ||
        !std::isfinite(pair.measured) || pair.encoder == 0.0) {
      throw ConfigError({path, number, 1},
                        "expected two finite numbers 'encoder measured' (encoder nonzero), got '" + content + "'");
    }
    pairs.push_back(pair);
  });
  if (pairs.size() < 2) throw ConfigError({path, 0, 0}, "needs at least two measurement lines");
  return pairs;
}

}  // namespace driftlab
