// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>

#include "estimators/sample_summary.h"
#include "estimators/statistics.h"
#include "estimators/trajectory_metrics.h"
#include "sim/config/config_error.h"
#include "sim/sweep/sweep_folder.h"
#include "sim/config/json_text.h"
#include "sim/config/xml_text.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

// Each estimator's metrics of a run folder's metrics.json.
std::map<std::string, std::map<std::string, double>> run_metrics(const std::string& dir) {
  const std::string file = (fs::path(dir) / "metrics.json").string();
  const JsonValue root = read_json_file(file);
  std::map<std::string, std::map<std::string, double>> out;
  for (const auto& [estimator, metrics] : json_member(root, "estimators", "object", file, "").items()) {
    if (!metrics.is_object()) throw ConfigError({file, 0, 0}, "estimators." + estimator + " must be an object");
    for (const auto& [metric, value] : metrics.items()) {
      out[estimator][metric] = json_to_double(value, file, "estimators." + estimator + "." + metric);
    }
  }
  return out;
}

std::string combination_text(const SweepPlan& plan, std::size_t combination) {
  std::string text;
  for (const ScenarioOverride& o : plan.grid_values(combination)) text += (text.empty() ? "" : ", ") + o.describe();
  return text;
}

// Per combination text, estimator, metric: seed → value over runs that finished.
using SweepValues = std::map<std::string, std::map<std::string, std::map<std::string, std::map<std::uint64_t, double>>>>;

SweepValues sweep_values(const SweepFolderContents& sweep) {
  SweepValues out;
  const auto& names = TrajectoryMetrics::names();
  for (const RunRecord& r : sweep.records) {
    const std::string combination = combination_text(sweep.plan, r.run.combination);
    // success_rate: 1 for a run that finished with every `expect:` bound of
    // the estimator held, 0 otherwise (an error or a tipped robot included).
    if (!r.ok()) {
      for (const std::string& name : sweep.estimator_names) out[combination][name][kSuccessRateMetric][r.run.seed] = 0.0;
      continue;
    }
    for (const EstimatorRecord& e : r.estimators) {
      for (std::size_t m = 0; m < names.size(); ++m) out[combination][e.name][names[m]][r.run.seed] = e.metrics[m];
      out[combination][e.name][kSuccessRateMetric][r.run.seed] = e.thresholds_missed == 0 ? 1.0 : 0.0;
    }
  }
  return out;
}

void holm(std::vector<MetricComparison>* metrics) {
  std::vector<MetricComparison*> tested;
  std::vector<double> p;
  for (MetricComparison& m : *metrics) {
    if (m.tested) tested.push_back(&m), p.push_back(m.change.p_value);
  }
  const std::vector<double> adjusted = holm_adjusted(p);
  for (std::size_t i = 0; i < tested.size(); ++i) {
    tested[i]->holm_p = adjusted[i];
    tested[i]->significant = adjusted[i] < 0.05;
  }
}

}  // namespace

// Long: two folders of either kind (run or sweep) read, matched metric by
// metric and paired over their seeds.
Comparison compare_folders(const std::string& a, const std::string& b) {
  const auto kind = [](const std::string& dir) {
    if (fs::exists(fs::path(dir) / "sweep.json")) return 's';
    if (fs::exists(fs::path(dir) / "metrics.json")) return 'r';
    throw ConfigError({dir, 0, 0}, "is neither a run folder (metrics.json) nor a sweep folder (sweep.json)");
  };
  const char kind_a = kind(a), kind_b = kind(b);
  if (kind_a != kind_b) throw ConfigError({b, 0, 0}, "compare needs two run folders or two sweep folders, not one of each");
  Comparison c;
  c.sweeps = kind_a == 's';
  if (!c.sweeps) {
    const auto ma = run_metrics(a), mb = run_metrics(b);
    for (const auto& [estimator, metrics] : ma) {
      if (!mb.count(estimator)) {
        c.notes.push_back("estimator " + estimator + " is only in " + a);
        continue;
      }
      for (const auto& [metric, value] : metrics) {
        const auto other = mb.at(estimator).find(metric);
        if (other == mb.at(estimator).end() || (!std::isfinite(value) && !std::isfinite(other->second))) continue;
        MetricComparison m;
        m.estimator = estimator;
        m.metric = metric;
        m.mean_a = value;
        m.mean_b = other->second;
        c.metrics.push_back(m);
      }
    }
    for (const auto& entry : mb) {
      if (!ma.count(entry.first)) c.notes.push_back("estimator " + entry.first + " is only in " + b);
    }
    c.notes.push_back("one run on each side: the changes are exact for these runs, but say nothing of significance; "
                      "sweep both (driftlab sweep) to judge them");
    return c;
  }
  const SweepFolderContents sa = read_sweep_folder(a), sb = read_sweep_folder(b);
  if (sa.plan.shard_count > 1 || sb.plan.shard_count > 1) {
    c.notes.push_back("a shard holds only part of its sweep: merge the shards (driftlab merge) first to compare whole sweeps");
  }
  const SweepValues va = sweep_values(sa), vb = sweep_values(sb);
  for (const RunRecord& r : sb.records) c.errors_b += !r.ok();
  const bool same_seeds = sa.plan.seeds == sb.plan.seeds;
  for (const auto& [combination, estimators] : va) {
    if (!vb.count(combination)) {
      c.notes.push_back("combination [" + combination + "] is only in " + a);
      continue;
    }
    for (const auto& [estimator, metrics] : estimators) {
      if (!vb.at(combination).count(estimator)) continue;
      for (const auto& [metric, by_seed_a] : metrics) {
        const auto& by_seed_b = vb.at(combination).at(estimator).at(metric);
        std::vector<double> xa, xb;
        for (const auto& entry : by_seed_a) xa.push_back(entry.second);
        for (const auto& entry : by_seed_b) xb.push_back(entry.second);
        const SampleSummary sum_a = summarize(xa), sum_b = summarize(xb);
        if (sum_a.count == 0 && sum_b.count == 0) continue;
        MetricComparison m;
        m.combination = combination;
        m.estimator = estimator;
        m.metric = metric;
        m.mean_a = sum_a.mean;
        m.mean_b = sum_b.mean;
        m.same_seeds = same_seeds;
        // Paired over the seeds both finished, when both swept the same
        // seeds; a seed A scored and B did not is B's loss.
        std::vector<double> pa, pb;
        for (const auto& [seed, value] : by_seed_a) {
          const auto other = by_seed_b.find(seed);
          const bool b_finite = other != by_seed_b.end() && std::isfinite(other->second);
          if (std::isfinite(value) && b_finite) pa.push_back(value), pb.push_back(other->second);
          m.lost_in_b += same_seeds && std::isfinite(value) && !b_finite;
        }
        if (!same_seeds && sum_a.non_finite == 0 && sum_a.count > 0) m.lost_in_b = sum_b.non_finite;  // B's NaNs where A never had one
        if (same_seeds && pa.size() >= 2) {
          m.change = paired_mean_difference(pa, pb);
          m.tested = true;
        } else if (!same_seeds && sum_a.count >= 2 && sum_b.count >= 2) {
          m.change = welch_mean_difference(xa, xb);
          m.tested = true;
        }
        c.metrics.push_back(m);
      }
    }
  }
  for (const auto& entry : vb) {
    if (!va.count(entry.first)) c.notes.push_back("combination [" + entry.first + "] is only in " + b);
  }
  holm(&c.metrics);
  return c;
}

void judge_margins(const std::vector<CompareMargin>& margins, Comparison* c) {
  using Verdict = MarginJudgement::Verdict;
  for (const CompareMargin& margin : margins) {
    bool found = false;
    for (const MetricComparison& m : c->metrics) {
      if (m.estimator != margin.estimator || m.metric != margin.metric) continue;
      found = true;
      MarginJudgement j;
      j.margin = margin;
      j.combination = m.combination;
      j.margin_abs = margin.relative ? margin.amount * std::abs(m.mean_a) : margin.amount;
      j.change = m.mean_b - m.mean_a;
      if (m.lost_in_b > 0) {
        j.verdict = Verdict::kExceeded;
        j.why = "the candidate has no value on " + std::to_string(m.lost_in_b) +
                (m.same_seeds ? " seed(s) the baseline scored" : " of its runs, and the baseline has one on every run");
      } else if (!m.tested) {
        j.why = "too few values to test (two a side are needed)";
      } else {
        j.paired = m.change.paired;
        const double sign = margin.rise ? 1.0 : -1.0;
        const double d = sign * m.change.difference, se = m.change.standard_error, df = m.change.degrees_of_freedom;
        if (se > 0.0) {
          j.p_exceeds = student_t_cdf(-(d - j.margin_abs) / se, df);  // P(T ≥ t) for t = (d − margin) / se
          j.bound = sign * (d + student_t_quantile(0.95, df) * se);
        } else {
          j.p_exceeds = d > j.margin_abs ? 0.0 : 1.0;
          j.bound = sign * d;
        }
        j.verdict = sign * j.bound <= j.margin_abs ? Verdict::kWithin : Verdict::kUndecided;
      }
      c->margins.push_back(j);
    }
    if (!found) {
      MarginJudgement j;
      j.margin = margin;
      j.why = "the metric is not in both sweeps";
      c->margins.push_back(j);
    }
  }
  // Holm over the judgements tested: a family of every margin and combination.
  std::vector<MarginJudgement*> tested;
  std::vector<double> p;
  for (MarginJudgement& j : c->margins) {
    if ((j.verdict == Verdict::kWithin || j.verdict == Verdict::kUndecided) && j.why.empty()) tested.push_back(&j), p.push_back(j.p_exceeds);
  }
  const std::vector<double> adjusted = holm_adjusted(p);
  for (std::size_t i = 0; i < tested.size(); ++i) {
    tested[i]->holm_p = adjusted[i];
    if (adjusted[i] < 0.05) tested[i]->verdict = Verdict::kExceeded;
  }
}

std::string MarginJudgement::verdict_text() const {
  switch (verdict) {
    case Verdict::kWithin: return "within the margin (shown)";
    case Verdict::kUndecided: return margin.prove ? "not shown within the margin" : "not shown beyond the margin";
    case Verdict::kExceeded: return "beyond the margin";
    case Verdict::kNotJudged: break;
  }
  return "not judged";
}

std::string MarginJudgement::text() const {
  char line[400];
  const std::string where = combination.empty() ? "" : " [" + combination + "]";
  if (!why.empty()) return margin.name() + where + ": " + verdict_text() + ": " + why;
  std::snprintf(line, sizeof line, "%s%s: change %+.4g, one-sided 95%% bound %+.4g against the margin %s%.4g (%s, p %.3g, Holm %.3g): %s",
                margin.name().c_str(), where.c_str(), change, bound, margin.rise ? "+" : "-", margin_abs,
                paired ? "paired by seed" : "Welch", p_exceeds, holm_p, verdict_text().c_str());
  return line;
}

bool Comparison::margins_hold() const {
  if (errors_b > 0) return false;
  for (const MarginJudgement& j : margins) {
    if (!j.passed()) return false;
  }
  return true;
}

JsonValue Comparison::json() const {
  JsonValue rows = JsonValue::array();
  for (const MetricComparison& m : metrics) {
    JsonValue row = JsonValue::object();
    row["combination"] = m.combination;
    row["estimator"] = m.estimator;
    row["metric"] = m.metric;
    row["mean_a"] = json_number(m.mean_a);
    row["mean_b"] = json_number(m.mean_b);
    row["tested"] = m.tested;
    if (m.tested) {
      row["change"] = json_number(m.change.difference);
      row["low"] = json_number(m.change.low);
      row["high"] = json_number(m.change.high);
      row["p"] = json_number(m.change.p_value);
      row["holm_p"] = json_number(m.holm_p);
      row["paired"] = m.change.paired;
    }
    row["significant"] = m.significant;
    rows.push_back(row);
  }
  JsonValue judged = JsonValue::array();
  for (const MarginJudgement& j : margins) {
    JsonValue row = JsonValue::object();
    row["margin"] = j.margin.name();
    row["combination"] = j.combination;
    row["estimator"] = j.margin.estimator;
    row["metric"] = j.margin.metric;
    row["verdict"] = j.verdict_text();
    row["passed"] = j.passed();
    row["margin_abs"] = json_number(j.margin_abs);
    row["change"] = json_number(j.change);
    row["bound"] = json_number(j.bound);
    row["p_exceeds"] = json_number(j.p_exceeds);
    row["holm_p"] = json_number(j.holm_p);
    if (!j.why.empty()) row["why"] = j.why;
    judged.push_back(row);
  }
  JsonValue out = JsonValue::object();
  out["rows"] = rows;
  out["margins"] = judged;
  out["candidate_errors"] = static_cast<double>(errors_b);
  return out;
}

std::string comparison_junit(const Comparison& c, const std::string& name) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n" + comparison_junit_suite(c, name) + "</testsuites>\n";
}

std::string comparison_junit_suite(const Comparison& c, const std::string& name) {
  std::size_t failures = c.errors_b > 0;
  for (const MarginJudgement& j : c.margins) failures += !j.passed();
  std::string out = "  <testsuite name=\"" + xml_escape(name) + ".expect_compare\" tests=\"" + std::to_string(c.margins.size() + 1) +
         "\" failures=\"" + std::to_string(failures) + "\">\n";
  out += "    <testcase classname=\"" + xml_escape(name) + ".expect_compare\" name=\"the candidate's runs finished\" time=\"0.000\">";
  if (c.errors_b > 0) out += "<failure message=\"" + std::to_string(c.errors_b) + " run(s) of the candidate ended in an error\"/>";
  out += "</testcase>\n";
  for (const MarginJudgement& j : c.margins) {
    const std::string label = j.margin.name() + (j.combination.empty() ? "" : " [" + j.combination + "]");
    out += "    <testcase classname=\"" + xml_escape(name) + ".expect_compare\" name=\"" + xml_escape(label) + "\" time=\"0.000\">";
    if (!j.passed()) out += "<failure message=\"" + xml_escape(j.text()) + "\"/>";
    out += "</testcase>\n";
  }
  return out + "  </testsuite>\n";
}

std::string Comparison::report() const {
  std::string out;
  char line[320];
  if (sweeps) {
    std::snprintf(line, sizeof line, "%-16s %-24s %12s %12s %12s %25s %9s %9s\n", "estimator", "metric", "mean A",
                  "mean B", "B - A", "95% interval", "p", "Holm p");
  } else {
    std::snprintf(line, sizeof line, "%-16s %-24s %14s %14s %14s %9s\n", "estimator", "metric", "A", "B", "B - A", "change");
  }
  out += line;
  std::string combination = "\x01";
  std::size_t significant = 0;
  for (const MetricComparison& m : metrics) {
    if (m.combination != combination) {
      combination = m.combination;
      if (!combination.empty()) out += "[" + combination + "]\n";
    }
    if (sweeps) {
      if (m.tested) {
        std::snprintf(line, sizeof line, "%-16s %-24s %12.6g %12.6g %12.4g   [%10.4g, %10.4g] %9.3g %9.3g%s\n",
                      m.estimator.c_str(), m.metric.c_str(), m.mean_a, m.mean_b, m.change.difference, m.change.low,
                      m.change.high, m.change.p_value, m.holm_p,
                      m.significant ? (m.change.difference > 0 ? "  higher" : "  lower") : "");
      } else {
        std::snprintf(line, sizeof line, "%-16s %-24s %12.6g %12.6g %12.4g   (too few values to test)\n",
                      m.estimator.c_str(), m.metric.c_str(), m.mean_a, m.mean_b, m.mean_b - m.mean_a);
      }
      significant += m.significant;
    } else {
      const double relative = m.mean_a != 0.0 ? 100.0 * (m.mean_b - m.mean_a) / std::abs(m.mean_a) : std::nan("");
      std::snprintf(line, sizeof line, "%-16s %-24s %14.8g %14.8g %14.6g %8.2f%%\n", m.estimator.c_str(),
                    m.metric.c_str(), m.mean_a, m.mean_b, m.mean_b - m.mean_a, relative);
    }
    out += line;
  }
  if (sweeps) {
    std::size_t tested = 0;
    for (const MetricComparison& m : metrics) tested += m.tested;
    std::snprintf(line, sizeof line,
                  "%zu of %zu tested changes are significant at 5%% after Holm's correction for %zu comparisons\n",
                  significant, tested, tested);
    out += line;
  }
  for (const std::string& note : notes) out += "note: " + note + "\n";
  if (!margins.empty()) {
    out += "expect_compare:\n";
    if (errors_b > 0) out += "  FAILED " + std::to_string(errors_b) + " run(s) of the candidate ended in an error\n";
    for (const MarginJudgement& j : margins) out += std::string(j.passed() ? "  PASSED " : "  FAILED ") + j.text() + "\n";
  }
  return out;
}

}  // namespace driftlab
