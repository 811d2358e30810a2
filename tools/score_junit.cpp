// SPDX-License-Identifier: Apache-2.0
#include "tools/score_junit.h"

#include <cstdio>
#include <sstream>

#include "sim/config/build_info.h"
#include "sim/config/xml_text.h"

namespace driftlab {

std::string score_junit(const std::string& truth_path, const std::vector<TrajectoryScore>& scores,
                        const std::vector<ScoreBoundOutcome>& outcomes) {
  std::size_t failures = 0;
  for (const ScoreBoundOutcome& o : outcomes) failures += !o.held;
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites name=\"driftlab score\" tests=\"" << scores.size() + outcomes.size() << "\" failures=\"" << failures
      << "\" errors=\"0\">\n";
  out << "  <testsuite name=\"score.estimates\" tests=\"" << scores.size() << "\" failures=\"0\" errors=\"0\">\n"
      << "    <properties>\n"
      << "      <property name=\"driftlab_version\" value=\"" << xml_escape(driftlab_version()) << "\"/>\n"
      << "      <property name=\"driftlab_revision\" value=\"" << xml_escape(driftlab_revision()) << "\"/>\n"
      << "      <property name=\"truth\" value=\"" << xml_escape(truth_path) << "\"/>\n"
      << "    </properties>\n";
  for (const TrajectoryScore& s : scores) {
    char text[256];
    std::snprintf(text, sizeof text, "%zu of %zu poses matched; APE translation RMSE %.6g m, RPE translation RMSE %.6g m; ATE %.6g m",
                  s.matched, s.matched + s.unmatched, s.ape_translation_m.rmse, s.rpe_translation_m.rmse, s.metrics.ate_rmse_m);
    out << "    <testcase classname=\"score.estimates\" name=\"" << xml_escape(s.name) << "\"><system-out>" << xml_escape(text)
        << "</system-out></testcase>\n";
  }
  out << "  </testsuite>\n";
  out << "  <testsuite name=\"score.expect\" tests=\"" << outcomes.size() << "\" failures=\"" << failures << "\" errors=\"0\">\n";
  for (const ScoreBoundOutcome& o : outcomes) {
    out << "    <testcase classname=\"score.expect\" name=\"" << xml_escape(o.bound.estimate + "." + o.bound.metric) << "\">";
    if (!o.held) out << "<failure message=\"" << xml_escape(o.describe()) << "\"/>";
    out << "</testcase>\n";
  }
  out << "  </testsuite>\n</testsuites>\n";
  return out.str();
}

}  // namespace driftlab
