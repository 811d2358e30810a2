// SPDX-License-Identifier: Apache-2.0
#include "sim/config/json_text.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"

namespace driftlab {

JsonValue json_number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

JsonValue json_flag(double value) {
  if (value == 1.0) return true;
  if (value == 0.0) return false;
  return nullptr;
}

std::string json_document(const JsonValue& value) { return value.dump(2) + "\n"; }

std::string json_line(const JsonValue& value) { return value.dump(); }

JsonValue read_json_file(const std::string& path) {
  const std::string text = read_config_text(path);
  JsonValue value;
  try {
    value = JsonValue::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is one past the offending character: turn it into a line and column.
    const std::size_t end = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    int line = 1, column = 1;
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error ..." → "syntax error ..."
    if (const auto colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
    throw ConfigError({path, line, column}, "not valid JSON: " + what);
  }
  return value;
}

const JsonValue& json_member(const JsonValue& object, const std::string& key, const char* type,
                             const std::string& file, const std::string& where) {
  const std::string name = where.empty() ? key : where + "." + key;
  if (!object.is_object()) throw ConfigError({file, 0, 0}, (where.empty() ? "the file" : where) + " must be an object");
  const auto it = object.find(key);
  if (it == object.end()) throw ConfigError({file, 0, 0}, name + " is missing");
  const std::string t = type;
  const bool ok = (t == "object" && it->is_object()) || (t == "array" && it->is_array()) ||
                  (t == "string" && it->is_string()) || (t == "number" && (it->is_number() || it->is_null())) ||
                  (t == "boolean" && it->is_boolean());
  if (!ok) throw ConfigError({file, 0, 0}, name + " must be a" + (t == "object" || t == "array" ? "n " : " ") + t);
  return *it;
}

double json_to_double(const JsonValue& value, const std::string& file, const std::string& where) {
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (value.is_boolean()) return value.get<bool>() ? 1.0 : 0.0;
  if (value.is_number()) return value.get<double>();
  throw ConfigError({file, 0, 0}, where + " must be a number");
}

}  // namespace driftlab
