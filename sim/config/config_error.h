// SPDX-License-Identifier: Apache-2.0
// The one error type that reaches users for bad input: a file position plus a
// message naming the field, rendered as `file:line:column: message`.
#pragma once

#include <stdexcept>
#include <string>

namespace driftlab {

struct SourcePosition {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
};

class ConfigError : public std::runtime_error {
 public:
  ConfigError(const SourcePosition& where, const std::string& message);
  const SourcePosition& where() const { return where_; }
  // The message without its position, as given.
  const std::string& message() const { return message_; }

 private:
  SourcePosition where_;
  std::string message_;
};

std::string format_position(const SourcePosition& where);

}  // namespace driftlab
