#include "sim/logs/log_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"

namespace driftlab {

std::vector<LogRecord> read_log_records(const std::string& path, const std::vector<std::string>& columns,
                                        std::size_t min_columns) {
  if (min_columns == 0) min_columns = columns.size();
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({path, 0, 0}, std::string("cannot open file: ") + std::strerror(errno));
  std::vector<LogRecord> records;
  std::string text;
  bool first = true;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find('\0') != std::string::npos) throw ConfigError({path, line, 1}, "binary data, not a text log");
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
      record.values.push_back(value);
    }
    records.push_back(record);
  }
  return records;
}

void for_each_content_line(const std::string& path, const std::function<void(int, const std::string&)>& take) {
  check_input_file(path);
  std::ifstream in(path);
  if (!in) throw ConfigError({path, 0, 0}, "cannot open file");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string content = line.substr(0, line.find('#'));
    if (content.find_first_not_of(" \t\r") != std::string::npos) take(number, content);
  }
}

}  // namespace driftlab
