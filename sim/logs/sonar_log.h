// SPDX-License-Identifier: Apache-2.0
// A log of sonar readings, one a line: t_s transducer range_m [max_range [kind]]
// (the columns `driftlab run --record` writes to log/sonar.txt). The
// transducer indexes the robot's sonars; max_range (0 or 1) defaults to
// range_m >= the model's maximum range; kind (a SonarReturnKind, for the
// trajectory hash) defaults to direct, or max_range for a max-range reading.
#pragma once

#include <string>
#include <vector>

#include "sim/logs/log_text.h"
#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

// The readings in stamp order (a stable sort); where each fired is unknown
// (X_map_sonar NaN). Throws ConfigError naming the file and line.
std::vector<SonarRecord> read_sonar_log(const std::string& path, const EstimationSetup& setup);
// The same rules over records from elsewhere (a bag's messages), in the same
// columns (NaN where a trailing one is absent); `source` names them in errors.
std::vector<SonarRecord> sonar_log_from_records(const std::vector<LogRecord>& records, const EstimationSetup& setup,
                                                const LogSource& source);

}  // namespace driftlab
