#include "sim/config_error.h"

namespace driftlab {

std::string format_position(const SourcePosition& where) {
  std::string out = where.file;
  if (where.line > 0) {
    out += ":" + std::to_string(where.line);
    if (where.column > 0) out += ":" + std::to_string(where.column);
  }
  return out;
}

ConfigError::ConfigError(const SourcePosition& where, const std::string& message)
    : std::runtime_error(format_position(where) + ": " + message), where_(where) {}

}  // namespace driftlab
