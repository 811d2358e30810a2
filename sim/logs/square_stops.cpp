#include "sim/logs/square_stops.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "sim/config/config_error.h"

namespace driftlab {

std::vector<SquareRunEnd> read_square_stops(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path, 0, 0}, "cannot open file");
  std::vector<SquareRunEnd> stops;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string content = line.substr(0, line.find('#'));
    if (content.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(content);
    std::string direction, rest;
    SquareRunEnd stop;
    if (!(fields >> direction >> stop.x_m >> stop.y_m) || (fields >> rest) || (direction != "cw" && direction != "ccw") ||
        !std::isfinite(stop.x_m) || !std::isfinite(stop.y_m)) {
      throw ConfigError({path, number, 1}, "expected 'cw X Y' or 'ccw X Y' (metres, the stop in the start frame), got '" +
                                                         content + "'");
    }
    stop.clockwise = direction == "cw";
    stops.push_back(stop);
  }
  return stops;
}

}  // namespace driftlab
