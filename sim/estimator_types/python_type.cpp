// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/python_type.h"

#include <filesystem>
#include <utility>

#include "sim/external/checked_estimator.h"
#include "sim/external/child_process.h"

namespace driftlab {

namespace {

PythonEstimatorMaker& python_maker() {
  static PythonEstimatorMaker maker;
  return maker;
}

// A dotted name of Python identifiers (ASCII): what `import` and getattr take.
bool python_dotted_name(const std::string& text, bool dots_allowed) {
  bool start = true;
  for (const char c : text) {
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (c == '.' && dots_allowed && !start) {
      start = true;
    } else if (letter || (digit && !start)) {
      start = false;
    } else {
      return false;
    }
  }
  return !start;
}

// module, class, python, timeout_s, hello_timeout_s and params.
PythonTypeSettings read_python(YamlMap& entry, const EstimatorReading&) {
  PythonTypeSettings settings;
  settings.module = entry.required_string("module");
  if (settings.module.size() > 256 || !python_dotted_name(settings.module, true)) {
    entry.fail("module", "must be a Python module name (my_filter, labs.filters), got '" + settings.module + "'");
  }
  settings.class_name = entry.required_string("class");
  if (settings.class_name.size() > 256 || !python_dotted_name(settings.class_name, false)) {
    entry.fail("class", "must be a Python class name (MyFilter), got '" + settings.class_name + "'");
  }
  settings.folder = std::filesystem::absolute(resolve_config_path(entry.file(), ".")).lexically_normal().string();
  settings.python = entry.string("python", settings.python);
  if (const std::string problem = program_problem(settings.python, settings.folder); !problem.empty()) {
    entry.fail("python", "'" + settings.python + "' " + problem);
  }
  ProcessEstimatorSettings& p = settings.process;
  p.timeout_s = entry.number("timeout_s", p.timeout_s, {1e-3, 3600.0, false});
  p.hello_timeout_s = entry.number("hello_timeout_s", p.hello_timeout_s, {1e-3, 3600.0, false});
  settings.params.file = entry.file();
  settings.params.field = entry.field("params");
  if (entry.has("params")) settings.params.node = entry.map("params").node();
  return settings;
}

// Over the pipe: `python3 -m driftlab_estimator MODULE:CLASS` in the config's
// folder, which (first on PYTHONPATH) is where the module is imported from.
std::unique_ptr<PoseEstimator> make_python_process(const EstimatorContext& context, const PythonTypeSettings& settings) {
  ProcessEstimatorSettings process = settings.process;
  process.command = {settings.python, "-m", "driftlab_estimator", settings.module + ":" + settings.class_name};
  process.working_directory = settings.folder;
  process.environment.push_back({"PYTHONPATH", python_path_for_programs(settings.folder)});
  auto estimator = std::make_unique<ProcessEstimator>(context, process, settings.params.map());
  const std::string label = "estimator '" + context.name + "' (python " + settings.module + "." + settings.class_name + ")";
  return std::make_unique<CheckedEstimator>(context.name, label, std::move(estimator));
}

std::unique_ptr<PoseEstimator> make_python(const EstimatorContext& context, const PythonTypeSettings& settings) {
  if (python_maker()) return python_maker()(context, settings);
  return make_python_process(context, settings);
}

}  // namespace

void set_python_estimator_maker(PythonEstimatorMaker maker) { python_maker() = std::move(maker); }

const EstimatorType& python_estimator_type() {
  static const EstimatorType type = [] {
    EstimatorType t = typed_estimator_type("python", read_python, make_python);
    t.localizes = EstimatorType::Localizes::kWhenSaid;
    t.needs_map = true;
    return t;
  }();
  return type;
}

}  // namespace driftlab
