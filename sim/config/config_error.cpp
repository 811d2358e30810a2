// SPDX-License-Identifier: Apache-2.0
#include "sim/config/config_error.h"

namespace driftlab {

namespace {
// An error is one line however odd the input it quotes: control characters
// (a newline inside a quoted value, binary junk) are written as escapes, and
// a quote longer than a line is cut in the middle.
constexpr std::size_t kLongestMessage = 600;

std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      static const char kHex[] = "0123456789abcdef";
      out += std::string("\\x") + kHex[byte >> 4] + kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  if (out.size() > kLongestMessage) {
    const std::size_t keep = kLongestMessage / 2;
    out = out.substr(0, keep) + " [... " + std::to_string(out.size() - 2 * keep) + " characters ...] " +
          out.substr(out.size() - keep);
  }
  return out;
}
}  // namespace

std::string format_position(const SourcePosition& where) {
  std::string out = where.file;
  if (where.line > 0) {
    out += ":" + std::to_string(where.line);
    if (where.column > 0) out += ":" + std::to_string(where.column);
  }
  return out;
}

ConfigError::ConfigError(const SourcePosition& where, const std::string& message)
    : std::runtime_error(one_line(format_position(where)) + ": " + one_line(message)), where_(where), message_(message) {}

}  // namespace driftlab
