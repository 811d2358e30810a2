// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/square_stops.h"

#include <cmath>
#include <sstream>

#include "sim/config/config_error.h"
#include "sim/logs/log_text.h"

namespace driftlab {

std::vector<SquareRunEnd> read_square_stops(const std::string& path) {
  std::vector<SquareRunEnd> stops;
  for_each_content_line(path, [&](int number, const std::string& content) {
    std::istringstream fields(content);
    std::string direction, rest;
    SquareRunEnd stop;
    if (!(fields >> direction >> stop.x_m >> stop.y_m) || (fields >> rest) || (direction != "cw" && direction != "ccw") ||
        !std::isfinite(stop.x_m) || !std::isfinite(stop.y_m)) {
      throw ConfigError({path, number, 1},
                        "expected 'cw X Y' or 'ccw X Y' (metres, the stop in the start frame), got '" + content + "'");
    }
    stop.clockwise = direction == "cw";
    stops.push_back(stop);
  });
  return stops;
}

}  // namespace driftlab
