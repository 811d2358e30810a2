#include "sim/logs/calibration_pairs.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "sim/config/config_error.h"

namespace driftlab {

std::vector<CalibrationPair> read_calibration_pairs(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path, 0, 0}, "cannot open file");
  std::vector<CalibrationPair> pairs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string content = line.substr(0, line.find('#'));
    if (content.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(content);
    CalibrationPair pair;
    std::string rest;
    if (!(fields >> pair.encoder >> pair.measured) || (fields >> rest) || !std::isfinite(pair.encoder) ||
        !std::isfinite(pair.measured) || pair.encoder == 0.0) {
      throw ConfigError({path, number, 1},
                                  "expected two finite numbers 'encoder measured' (encoder nonzero), got '" + content + "'");
    }
    pairs.push_back(pair);
  }
  if (pairs.size() < 2) throw ConfigError({path, 0, 0}, "needs at least two measurement lines");
  return pairs;
}

}  // namespace driftlab
