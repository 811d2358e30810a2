// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/log_text.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"
#include "sim/logs/read_progress.h"

namespace driftlab {

namespace {

constexpr int kMostLogLines = 1'000'000'000;  // lines are counted in an int
constexpr std::size_t kMostLineBytes = 64 * 1024;

// std::getline, but a line longer than kMostLineBytes is an error, not a
// gigabyte string (a binary file, or a log without newlines).
bool read_line(std::istream& in, std::string* text, const std::string& path, int line) {
  text->clear();
  std::streambuf* buffer = in.rdbuf();
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) return !text->empty();
    if (c == '\n') return true;
    if (text->size() == kMostLineBytes) throw ConfigError({path, line, 1}, "a line longer than 65536 bytes; not a text log");
    text->push_back(static_cast<char>(c));
  }
}

}  // namespace

std::string shortest_text(double value) {
  char text[40];
  // Stamps and distances as people write them, in plain decimals, when few enough digits say it exactly.
  if (std::abs(value) >= 1e-4 && std::abs(value) < 1e15) {
    for (int decimals = 0; decimals <= 9; ++decimals) {
      std::snprintf(text, sizeof text, "%.*f", decimals, value);
      if (std::strtod(text, nullptr) == value) return text;
    }
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(text, sizeof text, "%.*g", precision, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

std::vector<LogRecord> read_log_records(const std::string& path, const std::vector<std::string>& columns,
                                        std::size_t min_columns) {
  if (min_columns == 0) min_columns = columns.size();
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({path, 0, 0}, std::string("cannot open file: ") + std::strerror(errno));
  std::vector<LogRecord> records;
  std::string text;
  bool first = true;
  std::error_code size_error;
  const std::uintmax_t size = std::filesystem::file_size(path, size_error);
  ReadProgressReporter progress(path, size_error ? 0 : size);
  std::uint64_t bytes_read = 0;
  for (int line = 1; read_line(in, &text, path, line); ++line) {
    bytes_read += text.size() + 1;
    progress.at(bytes_read);
    if (text.find('\0') != std::string::npos) throw ConfigError({path, line, 1}, "binary data, not a text log");
    if (line == kMostLogLines) throw ConfigError({path, line, 1}, "more than 1000000000 lines; not a log driftlab reads");
    const std::string content = text.substr(0, text.find('#'));
    // Fields and the column each starts at.
    std::vector<std::pair<std::string, int>> fields;
    for (std::size_t i = 0; i < content.size();) {
      while (i < content.size() && (content[i] == ',' || content[i] == ' ' || content[i] == '\t' || content[i] == '\r')) ++i;
      if (i == content.size()) break;
      const std::size_t start = i;
      while (i < content.size() && content[i] != ',' && content[i] != ' ' && content[i] != '\t' && content[i] != '\r') ++i;
      fields.emplace_back(content.substr(start, i - start), static_cast<int>(start + 1));
    }
    if (fields.empty()) continue;
    char* end = nullptr;
    const bool numeric = (std::strtod(fields[0].first.c_str(), &end), *end == '\0');
    if (first && !numeric) {  // a header line
      first = false;
      continue;
    }
    first = false;
    if (fields.size() < min_columns || fields.size() > columns.size()) {
      std::string expected;
      for (const std::string& c : columns) expected += (expected.empty() ? "" : " ") + c;
      throw ConfigError({path, line, 1}, "expected " +
                                             (min_columns == columns.size() ? std::to_string(columns.size())
                                                                            : std::to_string(min_columns) + " to " +
                                                                                  std::to_string(columns.size())) +
                                             " fields (" + expected + "), got " + std::to_string(fields.size()));
    }
    LogRecord record;
    record.line = line;
    for (std::size_t f = 0; f < columns.size(); ++f) {
      if (f >= fields.size()) {
        record.values.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      const std::string& field = fields[f].first;
      errno = 0;
      const double value = std::strtod(field.c_str(), &end);
      if (*end != '\0' || !std::isfinite(value) || errno == ERANGE) {
        throw ConfigError({path, line, fields[f].second}, columns[f] + " must be a finite number, got '" + field + "'");
      }
      if (f == 0 && std::abs(value) > kMostLogStamp_s) {
        throw ConfigError({path, line, fields[f].second}, columns[f] + " must be a time in seconds within +-1e10 s, got '" +
                                                              field + "' (nanoseconds? divide by 1e9)");
      }
      record.values.push_back(value);
    }
    if (records.size() == kMostLogRecords) {
      throw ConfigError({path, line, 1}, "more than 50000000 records; at most 50000000 a log (split it, or thin it out)");
    }
    records.push_back(record);
  }
  return records;
}

void check_planar_pose(double x_m, double y_m, double theta_rad, const SourcePosition& where, const std::string& prefix) {
  for (const auto& [name, value] : {std::pair<const char*, double>{"x_m", x_m}, {"y_m", y_m}}) {
    if (!(std::abs(value) <= kMostPlanarCoordinate_m)) {
      throw ConfigError(where, prefix + name + " must be a finite position within +-1e7 m (10,000 km), got " + shortest_text(value));
    }
  }
  if (!std::isfinite(theta_rad)) throw ConfigError(where, prefix + "the heading must be finite, got " + shortest_text(theta_rad));
}

void for_each_content_line(const std::string& path, const std::function<void(int, const std::string&)>& take) {
  check_input_file(path);
  std::ifstream in(path);
  if (!in) throw ConfigError({path, 0, 0}, "cannot open file");
  std::string line;
  for (int number = 1; read_line(in, &line, path, number); ++number) {
    if (number == kMostLogLines) throw ConfigError({path, number, 1}, "more than 1000000000 lines; not a file driftlab reads");
    const std::string content = line.substr(0, line.find('#'));
    if (content.find_first_not_of(" \t\r") != std::string::npos) take(number, content);
  }
}

}  // namespace driftlab
