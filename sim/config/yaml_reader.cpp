// SPDX-License-Identifier: Apache-2.0
#include "sim/config/yaml_reader.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/config/nearest_name.h"

namespace driftlab {

namespace {
std::string describe(const YAML::Node& value) {
  switch (value.Type()) {
    case YAML::NodeType::Scalar: return "'" + value.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    default: return "nothing";
  }
}

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
}  // namespace

SourcePosition position_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

void check_config_file_size(const std::string& path) {
  // A config is a page or two; a huge file is a mistake, not worth the parse.
  constexpr std::uintmax_t kMaxConfigBytes = 10u << 20;
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  if (!error && bytes > kMaxConfigBytes) {
    throw ConfigError({path, 0, 0}, "is " + std::to_string(bytes >> 20) + " MB: a config file may be at most 10 MB");
  }
}

void check_input_file(const std::string& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) {
    throw ConfigError({path, 0, 0}, "cannot open file: No such file or directory");
  }
  if (status.type() == std::filesystem::file_type::directory) throw ConfigError({path, 0, 0}, "is a folder, not a file");
  if (!error && status.type() != std::filesystem::file_type::regular) {
    throw ConfigError({path, 0, 0}, "is not a regular file (a FIFO, a socket or a device)");
  }
}

std::string read_config_text(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({path, 0, 0}, std::string("cannot open file: ") + std::strerror(errno));
  check_config_file_size(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

YAML::Node parse_yaml_text(const std::string& text, const std::string& path) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) {
      throw ConfigError({path, 1, 1}, "expected a map of settings at the top level, got " +
                                          describe(root));
    }
    return root;
  } catch (const YAML::ParserException& e) {
    throw ConfigError({path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg);
  }
}

YAML::Node load_yaml_file(const std::string& path) { return parse_yaml_text(read_config_text(path), path); }

YamlMap::YamlMap(YAML::Node node, std::string file, std::string field_path)
    : node_(std::move(node)), file_(std::move(file)), field_path_(std::move(field_path)) {
  if (!node_.IsMap()) {
    throw ConfigError(position_of(node_, file_),
                      (field_path_.empty() ? std::string("document") : field_path_) +
                          " must be a map, got " + describe(node_));
  }
  // yaml-cpp keeps both entries of a duplicated key; a config must not.
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (!seen.insert(key).second) {
      throw ConfigError(position_of(entry.first, file_), field(key) + " is given twice");
    }
  }
}

std::string YamlMap::field(const std::string& key) const {
  return field_path_.empty() ? key : field_path_ + "." + key;
}

bool YamlMap::has(const std::string& key) const {
  asked_keys_.insert(key);
  return static_cast<bool>(node_[key]);
}

std::string YamlMap::unread_near(const std::string& key) const {
  if (!node_.IsMap()) return "";
  std::vector<std::string> unread;
  for (const auto& entry : node_) {
    if (entry.first.IsScalar() && !read_keys_.count(entry.first.Scalar())) unread.push_back(entry.first.Scalar());
  }
  return nearest_name(key, unread);
}

void YamlMap::fail(const std::string& key, const std::string& message) const {
  const YAML::Node value = node_[key];
  const SourcePosition where = value ? position_of(value, file_) : position_of(node_, file_);
  throw ConfigError(where, field(key) + " " + message);
}

YAML::Node YamlMap::value(const std::string& key) {
  read_keys_.insert(key);
  YAML::Node found = node_[key];
  if (!found) {
    // `duraton_s: 60` should not read as "duration_s is required".
    if (const std::string typo = unread_near(key); !typo.empty()) {
      SourcePosition where = position_of(node_, file_);
      for (const auto& entry : node_) {
        if (entry.first.IsScalar() && entry.first.Scalar() == typo) where = position_of(entry.first, file_);
      }
      throw ConfigError(where,
                        field(typo) + " is not a known key (did you mean " + key + "?); " + field(key) + " is required");
    }
    fail(key, "is required");
  }
  return found;
}

double YamlMap::to_number(const YAML::Node& value, const std::string& key,
                          const NumberRule& rule) const {
  double number = 0.0;
  if (!value.IsScalar()) fail(key, "must be a number, got " + describe(value));
  try {
    number = value.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number, got " + describe(value));
  }
  if (!std::isfinite(number)) fail(key, "must be a finite number, got " + value.Scalar());
  const bool below = rule.min_exclusive ? !(number > rule.min) : number < rule.min;
  if (below || number > rule.max) {
    std::string expected;
    if (std::isfinite(rule.min)) expected += (rule.min_exclusive ? "> " : ">= ") + format_number(rule.min);
    if (std::isfinite(rule.max)) expected += (expected.empty() ? "<= " : " and <= ") + format_number(rule.max);
    fail(key, "must be " + expected + ", got " + value.Scalar());
  }
  return number;
}

double YamlMap::number(const std::string& key, double default_value, const NumberRule& rule) {
  read_keys_.insert(key);
  if (!has(key)) return default_value;
  return to_number(node_[key], key, rule);
}

double YamlMap::required_number(const std::string& key, const NumberRule& rule) {
  return to_number(value(key), key, rule);
}

std::int64_t YamlMap::integer(const std::string& key, std::int64_t default_value, std::int64_t min_value,
                              std::int64_t max_value) {
  read_keys_.insert(key);
  if (!has(key)) return default_value;
  const YAML::Node found = node_[key];
  std::int64_t number = 0;
  if (!found.IsScalar()) fail(key, "must be an integer, got " + describe(found));
  try {
    number = found.as<std::int64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer, got " + describe(found));
  }
  if (number < min_value) fail(key, "must be >= " + std::to_string(min_value) + ", got " + found.Scalar());
  if (number > max_value) fail(key, "must be <= " + std::to_string(max_value) + ", got " + found.Scalar());
  return number;
}

bool YamlMap::boolean(const std::string& key, bool default_value) {
  read_keys_.insert(key);
  if (!has(key)) return default_value;
  const YAML::Node found = node_[key];
  try {
    if (found.IsScalar()) return found.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(key, "must be true or false, got " + describe(found));
}

std::string YamlMap::string(const std::string& key, const std::string& default_value) {
  read_keys_.insert(key);
  if (!has(key)) return default_value;
  const YAML::Node found = node_[key];
  if (!found.IsScalar() || found.Scalar().empty()) {
    fail(key, "must be a non-empty string, got " + describe(found));
  }
  return found.Scalar();
}

std::string YamlMap::required_string(const std::string& key) {
  value(key);
  return string(key, "");
}

std::vector<double> YamlMap::required_numbers(const std::string& key, std::size_t count, const NumberRule& rule) {
  const YAML::Node found = value(key);
  if (!found.IsSequence() || found.size() != count) {
    fail(key, "must be a list of " + std::to_string(count) + " numbers, got " + describe(found));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(to_number(found[i], key, rule));
  return out;
}

std::array<double, 2> YamlMap::required_vec2(const std::string& key, const NumberRule& rule) {
  const std::vector<double> v = required_numbers(key, 2, rule);
  return {v[0], v[1]};
}

std::array<double, 3> YamlMap::required_vec3(const std::string& key, const NumberRule& rule) {
  const std::vector<double> v = required_numbers(key, 3, rule);
  return {v[0], v[1], v[2]};
}

YamlMap YamlMap::map(const std::string& key) {
  return YamlMap(value(key), file_, field(key));
}

std::vector<YAML::Node> YamlMap::sequence(const std::string& key) {
  read_keys_.insert(key);
  if (!has(key)) return {};
  const YAML::Node found = node_[key];
  if (!found.IsSequence()) fail(key, "must be a list, got " + describe(found));
  return std::vector<YAML::Node>(found.begin(), found.end());
}

std::vector<std::string> YamlMap::keys() {
  std::vector<std::string> out;
  for (const auto& entry : node_) {
    out.push_back(entry.first.Scalar());
    read_keys_.insert(out.back());
  }
  return out;
}

void YamlMap::finish() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (!read_keys_.count(key)) {
      std::vector<std::string> known(asked_keys_.begin(), asked_keys_.end());
      known.insert(known.end(), read_keys_.begin(), read_keys_.end());
      const std::string near = nearest_name(key, known);
      throw ConfigError(position_of(entry.first, file_),
                        field(key) + " is not a known key" + (near.empty() ? "" : " (did you mean " + near + "?)"));
    }
  }
}

std::string resolve_config_path(const std::string& config_path, const std::string& relative) {
  const std::filesystem::path base = std::filesystem::path(config_path).parent_path();
  return (base / relative).lexically_normal().string();
}

std::string one_of_text(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += "'" + names[i] + "'";
  }
  return text;
}

}  // namespace driftlab
