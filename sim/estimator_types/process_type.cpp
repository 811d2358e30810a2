// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/process_type.h"

#include <filesystem>

#include "sim/external/checked_estimator.h"
#include "sim/external/child_process.h"

namespace driftlab {

namespace {

// command, working_directory, timeout_s and hello_timeout_s; the program is looked for here,
// its params are read when it starts.
ProcessTypeSettings read_process(YamlMap& entry, const EstimatorReading&) {
  ProcessTypeSettings settings;
  const std::string& source = entry.file();
  ProcessEstimatorSettings& p = settings.process;
  const std::vector<YAML::Node> command = entry.sequence("command");
  if (command.empty()) entry.fail("command", "is required: the program and its arguments, e.g. [python3, my_filter.py]");
  if (command.size() > 256) entry.fail("command", "may hold at most 256 words");
  for (const YAML::Node& word : command) {
    if (!word.IsScalar() || word.Scalar().empty()) entry.fail("command", "must be a list of non-empty strings");
    p.command.push_back(word.Scalar());
  }
  // The program runs in the config's folder (or one relative to it), so its relative paths are the config's.
  const std::string folder = resolve_config_path(source, entry.string("working_directory", "."));
  p.working_directory = std::filesystem::absolute(folder).lexically_normal().string();
  std::error_code error;
  if (!std::filesystem::is_directory(p.working_directory, error)) {
    entry.fail("working_directory", "'" + p.working_directory + "' is not a folder");
  }
  if (const std::string problem = program_problem(p.command[0], p.working_directory); !problem.empty()) {
    entry.fail("command", "'" + p.command[0] + "' " + problem);
  }
  p.timeout_s = entry.number("timeout_s", p.timeout_s, {1e-3, 3600.0, false});
  p.hello_timeout_s = entry.number("hello_timeout_s", p.hello_timeout_s, {1e-3, 3600.0, false});
  settings.params.file = source;
  settings.params.field = entry.field("params");
  if (entry.has("params")) settings.params.node = entry.map("params").node();
  return settings;
}

std::unique_ptr<PoseEstimator> make_process(const EstimatorContext& context, const ProcessTypeSettings& settings) {
  ProcessEstimatorSettings process = settings.process;
  // `import driftlab_estimator` works in every program driftlab starts.
  process.environment.push_back({"PYTHONPATH", python_path_for_programs()});
  auto estimator = std::make_unique<ProcessEstimator>(context, process, settings.params.map());
  const std::string label = "estimator '" + context.name + "' (process)";
  return std::make_unique<CheckedEstimator>(context.name, label, std::move(estimator));
}

}  // namespace

const EstimatorType& process_estimator_type() {
  static const EstimatorType type = [] {
    EstimatorType t = typed_estimator_type("process", read_process, make_process);
    t.localizes = EstimatorType::Localizes::kWhenSaid;
    t.needs_map = true;
    return t;
  }();
  return type;
}

}  // namespace driftlab
