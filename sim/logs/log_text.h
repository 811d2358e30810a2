// SPDX-License-Identifier: Apache-2.0
// The text of a recorded log: one record a line, fields separated by commas
// or white space, '#' starting a comment, blank lines skipped, and a first
// line whose first field is not a number taken as a header. Every field must
// be a finite number; a bad one is a ConfigError at its file, line and column.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sim/config/config_error.h"

namespace driftlab {

constexpr double kMostLogStamp_s = 1e10;                // about 317 years either side of 0
constexpr double kMostPlanarCoordinate_m = 1e7;         // 10,000 km: a pose beyond it is no robot's
constexpr std::size_t kMostLogRecords = 50'000'000;     // a week at 80 Hz; about 5 GB in memory

struct LogRecord {
  int line = 0;                // 1-based: a text log's line, or a bag topic's message
  std::vector<double> values;  // as many as the log's columns
};

// Where a log's records came from, for the messages about them: the lines of
// a text file, or the messages of one topic of a bag.
struct LogSource {
  std::string file;
  std::string topic;  // empty for a text file

  // A text log's record is at its line; a bag's at the file, its topic and
  // message then named by prefix().
  SourcePosition at(int record) const { return topic.empty() ? SourcePosition{file, record, 0} : SourcePosition{file, 0, 0}; }
  std::string prefix(int record) const {
    return topic.empty() ? "" : "topic " + topic + ", message " + std::to_string(record) + ": ";
  }
};

// Throws ConfigError at `where` (with `prefix`, a bag's topic and message)
// unless x and y are finite and within ±kMostPlanarCoordinate_m and the
// heading is finite: an absurd pose would score as overflow, not as error.
void check_planar_pose(double x_m, double y_m, double theta_rad, const SourcePosition& where, const std::string& prefix = "");

// Reads every record of `path`, each with exactly `columns.size()` fields
// (`min_columns` or more when given: trailing ones optional, NaN when absent).
// `columns` name the fields in messages ("t_s", "left_ticks"). The first is
// the record's time stamp in seconds, within ±kMostLogStamp_s (nanosecond
// stamps are refused, and no gap between stamps can outgrow a double's
// precision); at most kMostLogRecords records a log.
std::vector<LogRecord> read_log_records(const std::string& path, const std::vector<std::string>& columns,
                                        std::size_t min_columns = 0);

// A stamp or other number as a log would have written it: the shortest text
// that reads back to the same double ("1248444187.156", not "1248444187.1559999").
std::string shortest_text(double value);

// Calls `take(line, content)` for every line of a hand-written measurements
// file that holds more than white space once its '#' comment is cut (line
// 1-based, content without the comment); ConfigError when it cannot be opened.
void for_each_content_line(const std::string& path, const std::function<void(int, const std::string&)>& take);

}  // namespace driftlab
