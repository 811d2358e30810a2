// SPDX-License-Identifier: Apache-2.0
// `driftlab._driftlab`: the C++ under the Python module `driftlab`
// (tools/python/driftlab/__init__.py holds its interface and documentation):
// scenarios loaded by the command line's reader, runs and replays whose
// results come back as NumPy arrays and the run folder's metrics.json text,
// and sweeps by the command line's own sweep. Estimators written in Python
// run in-process (python_estimator.h): those given as objects and a
// scenario's `type: python` entries alike. The interpreter's lock is let go
// while driftlab's C++ runs, and taken for each Python call and, at every
// record or sweep progress, to see whether Ctrl-C was pressed.
#include <Python.h>
#include <dlfcn.h>
#include <signal.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "estimators/map_ray_caster.h"
#include "estimators/random_stream.h"
#include "estimators/simd_path.h"
#include "sim/config/build_info.h"
#include "sim/config/config_error.h"
#include "sim/config/install_layout.h"
#include "sim/estimator_types/python_type.h"
#include "sim/external/checked_estimator.h"
#include "sim/logs/log_replay.h"
#include "sim/model/world_map.h"
#include "sim/run/run_cost.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "sim/session/estimator_factory.h"
#include "sim/session/expectations.h"
#include "sim/session/owned_folder.h"
#include "sim/session/run_folder.h"
#include "tools/python/python_estimator.h"
#include "tools/score_command.h"
#include "tools/score_sweep.h"
#include "tools/sweep_commands.h"

namespace py = pybind11;
using namespace driftlab;

namespace {

// A scenario as loaded, with what it was loaded from (a sweep loads it again, per combination).
struct LoadedScenario {
  std::shared_ptr<const Scenario> scenario;
  std::string path;
  std::vector<std::pair<std::string, std::string>> overrides;  // (key, YAML text)
};

std::vector<ScenarioOverride> scenario_overrides(const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::vector<ScenarioOverride> overrides;
  for (const auto& [key, value] : pairs) {
    ScenarioOverride o = parse_override(key + "=" + value, "overrides");
    o.flag = "overrides";
    overrides.push_back(std::move(o));
  }
  return overrides;
}

// An estimator given to run() or sweep() as a Python object.
struct ObjectSettings {
  SharedPyObject factory;
  std::string qualname;  // for messages: my_filter.MyFilter
  YAML::Node params;
  std::string params_field;  // estimators.mine.params
  double call_limit_s = 0.0;
};

const EstimatorType& object_estimator_type() {
  static const EstimatorType type = [] {
    EstimatorType t;
    t.name = "python";
    t.localizes = EstimatorType::Localizes::kWhenSaid;
    t.needs_map = true;
    t.make = [](const EstimatorContext& context, const EstimatorConfig& config) {
      const auto& settings = *config.settings_as<ObjectSettings>();
      py::gil_scoped_acquire lock;
      return make_python_estimator(context, *settings.factory, YamlMap(settings.params, "estimators= (Python)", settings.params_field),
                                   "estimator '" + context.name + "' (python " + settings.qualname + ")",
                                   settings.call_limit_s);
    };
    return t;
  }();
  return type;
}

// JSON as YAML nodes made here, which carry no file position: a refused
// parameter is named by its field alone, as an override's value is.
YAML::Node yaml_of_json(const nlohmann::json& value) {
  if (value.is_object()) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [key, item] : value.items()) map[key] = yaml_of_json(item);
    return map;
  }
  if (value.is_array()) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& item : value) list.push_back(yaml_of_json(item));
    return list;
  }
  if (value.is_null()) return YAML::Node(YAML::NodeType::Null);
  if (value.is_string()) {
    YAML::Node text(value.get<std::string>());
    text.SetTag("!");  // as a quoted scalar: a string, whatever it spells ("true", "1e3")
    return text;
  }
  return YAML::Node(value.dump());  // a number or a bool, as its shortest text
}

// estimators=: (name, factory, qualname, params as JSON text, localizes, timeout_s) each, checked in Python.
struct GivenEstimator {
  std::string name;
  SharedPyObject factory;
  std::string qualname;
  YAML::Node params;
  bool localizes = false;
  double timeout_s = 0.0;
};

std::vector<GivenEstimator> given_estimators(const py::list& entries) {
  std::vector<GivenEstimator> given;
  for (const py::handle entry : entries) {
    const py::tuple t = py::reinterpret_borrow<py::tuple>(entry);
    GivenEstimator g;
    g.name = t[0].cast<std::string>();
    g.factory = share_py_object(py::reinterpret_borrow<py::object>(t[1]));
    g.qualname = t[2].cast<std::string>();
    g.params = yaml_of_json(nlohmann::json::parse(t[3].cast<std::string>()));
    g.localizes = t[4].cast<bool>();
    g.timeout_s = t[5].cast<double>();
    given.push_back(std::move(g));
  }
  return given;
}

// Each given estimator replaces the scenario's of its name, or joins them.
void add_estimators(EstimationSetup* setup, const std::vector<GivenEstimator>& given) {
  for (const GivenEstimator& g : given) {
    EstimatorConfig config;
    config.name = g.name;
    config.type = &object_estimator_type();
    config.localizes = g.localizes;
    config.settings = ObjectSettings{g.factory, g.qualname, g.params, "estimators." + g.name + ".params", g.timeout_s};
    auto same = std::find_if(setup->estimators.begin(), setup->estimators.end(),
                             [&](const EstimatorConfig& c) { return c.name == g.name; });
    if (same != setup->estimators.end()) {
      *same = std::move(config);
    } else {
      setup->estimators.push_back(std::move(config));
    }
  }
}

// Called at every record and sweep progress: Ctrl-C (or any signal handler's exception) stops the work.
void check_signals() {
  py::gil_scoped_acquire lock;
  if (PyErr_CheckSignals() == 0) return;
  py::error_already_set error;
  keep_python_error(py::reinterpret_borrow<py::object>(error.value()));
  throw RunInterrupted();
}

py::array_t<double> poses_array(const Trajectory& trajectory) {
  py::array_t<double> out({static_cast<py::ssize_t>(trajectory.size()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    a(k, 0) = trajectory[i].pose.x_m, a(k, 1) = trajectory[i].pose.y_m, a(k, 2) = trajectory[i].pose.theta_rad;
  }
  return out;
}

// A run's (or replay's) arrays and its metrics.json text, for driftlab.RunResult.
py::dict result_dict(const EstimationSetup& setup, const RunResult& result,
                     const std::vector<ExpectationOutcome>& outcomes) {
  py::dict d;
  d["metrics_json"] = metrics_json(setup, result, outcomes);
  d["passed"] = run_passed(result, outcomes);
  py::array_t<double> t(static_cast<py::ssize_t>(result.truth.size()));
  for (std::size_t i = 0; i < result.truth.size(); ++i) t.mutable_at(static_cast<py::ssize_t>(i)) = result.truth[i].t_s;
  d["t_s"] = t;
  d["truth"] = poses_array(result.truth);
  py::dict estimates;
  for (const EstimateResult& e : result.estimates) {
    py::dict one;
    py::array_t<double> et(static_cast<py::ssize_t>(e.trajectory.size()));
    for (std::size_t i = 0; i < e.trajectory.size(); ++i) et.mutable_at(static_cast<py::ssize_t>(i)) = e.trajectory[i].t_s;
    one["t_s"] = et;
    one["poses"] = poses_array(e.trajectory);
    if (!e.covariances.empty()) {
      py::array_t<double> c({static_cast<py::ssize_t>(e.covariances.size()), py::ssize_t{3}, py::ssize_t{3}});
      auto a = c.mutable_unchecked<3>();
      for (std::size_t i = 0; i < e.covariances.size(); ++i) {
        for (int r = 0; r < 3; ++r) {
          for (int k = 0; k < 3; ++k) a(static_cast<py::ssize_t>(i), r, k) = e.covariances[i](r, k);
        }
      }
      one["covariances"] = c;
      py::array_t<double> nees(static_cast<py::ssize_t>(e.nees.size()));
      for (std::size_t i = 0; i < e.nees.size(); ++i) nees.mutable_at(static_cast<py::ssize_t>(i)) = e.nees[i];
      one["nees"] = nees;
    } else {
      one["covariances"] = py::none();
      one["nees"] = py::none();
    }
    estimates[py::str(e.name)] = one;
  }
  d["estimates"] = estimates;
  return d;
}

// The result judged by the setup's bounds, its run folder written (when
// out= names one) from the whole result, and its arrays for Python.
py::dict finish_run(const std::string& out, const EstimationSetup& setup, const RunResult& result) {
  const std::vector<ExpectationOutcome> outcomes = check_expectations(setup.expectations, result);
  if (!out.empty()) write_run_folder(out, setup, result, outcomes);
  return result_dict(setup, result, outcomes);
}

// One run or replay at a time in this process: Bullet and the renderer keep
// process-wide state (a sweep's runs are processes for the same reason).
// Taken with the interpreter's lock let go, so that a run waiting here never
// holds up the Python estimators of the one in progress.
std::mutex& one_run_at_a_time() {
  static std::mutex mutex;
  return mutex;
}

// A run's out= refused before the run, not after it: a folder of the user's
// is never replaced (std::runtime_error naming it, as the command line's).
template <typename Body>
RunResult run_unlocked(const std::string& out, const EstimationSetup& setup, Body&& body) {
  if (!out.empty()) check_replaceable(out, "run folder");
  py::gil_scoped_release unlocked;
  const std::lock_guard<std::mutex> only_run(one_run_at_a_time());
  try {
    return body();
  } catch (const EstimatorFailure& failure) {
    if (!out.empty()) write_failed_run_folder(out, setup, failure.what(), failure.estimator(), failure.log());
    throw;
  }
}

py::dict run_binding(const LoadedScenario& loaded, const py::list& estimators, const std::string& out, bool allow_large) {
  Scenario scenario = *loaded.scenario;
  add_estimators(&scenario, given_estimators(estimators));
  if (const std::string excess = run_cost_excess(estimate_run_cost(scenario, true)); !allow_large && !excess.empty()) {
    throw std::invalid_argument(scenario.source_file + ": " + excess + "; give allow_large=True to run it anyway");
  }
  RunOptions options;
  options.recording.before_record = check_signals;
  const RunResult result = run_unlocked(out, scenario, [&] { return run_scenario(scenario, options); });
  return finish_run(out, scenario, result);
}

py::dict replay_binding(const std::string& config_path, const py::list& estimators, const std::string& out, bool allow_large) {
  ReplayConfig config = load_replay_config(config_path);
  add_estimators(&config.setup, given_estimators(estimators));
  if (const double bytes = replay_log_memory_bytes(config); !allow_large && bytes > CostLimits{}.memory_bytes) {
    throw std::invalid_argument(config_path + ": would hold about " + std::to_string(bytes / 1e9) +
                                " GB of memory for its logs; give allow_large=True to replay it anyway");
  }
  RecordOptions recording;
  recording.before_record = check_signals;
  const RunResult result = run_unlocked(out, config.setup, [&] { return replay_log(config, recording); });
  return finish_run(out, config.setup, result);
}

// The state os.fork keeps right around a fork, for each sweep worker.
ForkHooks python_fork_hooks() {
  auto state = std::make_shared<PyGILState_STATE>();
  ForkHooks hooks;
  hooks.before = [state] {
    *state = PyGILState_Ensure();
    PyOS_BeforeFork();
  };
  hooks.in_parent = [state] {
    PyOS_AfterFork_Parent();
    PyGILState_Release(*state);
  };
  // The worker keeps the lock for its life: it is one thread, and ends with
  // _exit. It ignores Ctrl-C, which reaches its whole process group: the
  // coordinator stops the sweep and kills it, and no run is recorded as an
  // error that was only interrupted (a resumed sweep makes it again).
  hooks.in_child = [] {
    PyOS_AfterFork_Child();
    ::signal(SIGINT, SIG_IGN);
  };
  return hooks;
}

struct SweepArguments {
  std::string path;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::string seeds;
  std::vector<std::string> grid;
  int workers = 0;
  std::string out;
  bool check = false;
  bool resume = false;
  bool allow_large = false;
  std::string junit;
};

int sweep_binding(const SweepArguments& a, const py::list& estimators) {
  SweepCommandOptions options;
  options.scenario_file = a.path;
  options.seeds = a.seeds;
  for (const auto& [key, value] : a.overrides) options.sets.push_back(key + "=" + value);
  options.grid = a.grid;
  options.workers = a.workers;
  options.out_dir = a.out;
  options.check = a.check;
  options.resume = a.resume;
  options.allow_large = a.allow_large;
  options.junit_file = a.junit;
  options.quiet = true;
  options.handle_signals = false;
  const std::vector<GivenEstimator> given = given_estimators(estimators);
  options.adjust_scenario = [given](Scenario* scenario) { add_estimators(scenario, given); };
  options.on_progress = [](const SweepProgress&) { check_signals(); };
  options.fork_hooks = python_fork_hooks();
  py::gil_scoped_release unlocked;
  return sweep_command(options);
}

py::dict scenario_facts(const LoadedScenario& loaded) {
  const Scenario& s = *loaded.scenario;
  py::dict d;
  d["name"] = s.name;
  d["description"] = s.description;
  d["source_file"] = s.source_file;
  d["seed"] = s.seed;
  d["duration_s"] = s.duration_s;
  d["record_period_s"] = s.record_period_s;
  py::list names;
  for (const EstimatorConfig& e : s.estimators) names.append(e.name);
  d["estimators"] = names;
  d["sweep_seeds"] = s.sweep_seed_count;
  d["has_sweep_bounds"] = !s.sweep_expectations.empty();
  d["world"] = s.world.source_file;
  d["robot"] = s.robot.source_file;
  return d;
}

// `type: python` entries of a scenario, made in this interpreter: their
// module imported from the config's folder, first on sys.path while it is.
std::unique_ptr<PoseEstimator> make_named_python(const EstimatorContext& context, const PythonTypeSettings& settings) {
  py::gil_scoped_acquire lock;
  const py::module_ client = py::module_::import("driftlab_estimator");
  py::list path = py::module_::import("sys").attr("path");
  path.insert(0, settings.folder);
  py::object factory;
  try {
    factory = client.attr("import_estimator")(settings.module, settings.class_name);
  } catch (py::error_already_set& e) {
    path.attr("remove")(settings.folder);
    if (e.matches(client.attr("ParamError"))) settings.params.map().fail("", py::str(e.value().attr("message")));
    throw;
  }
  path.attr("remove")(settings.folder);
  return make_python_estimator(context, factory, settings.params.map(),
                               "estimator '" + context.name + "' (python " + settings.module + "." + settings.class_name + ")",
                               settings.process.timeout_s);
}

// One of the score's settings (ScoreCommandOptions::settings) as an attribute of ScoreOptions.
template <typename Value>
void def_setting(py::class_<ScoreCommandOptions>& options, const char* name, Value ScoreSettings::*field) {
  options.def_property(name, [field](const ScoreCommandOptions& o) { return o.settings.*field; },
                       [field](ScoreCommandOptions& o, Value v) { o.settings.*field = v; });
}

// `driftlab score` of files (not a sweep folder): its --json summary's scores,
// verdicts and whether every bound held, as JSON text.
std::string score_binding(const ScoreCommandOptions& options) {
  if (is_sweep_with_bags(options.truth)) {
    throw std::invalid_argument(options.truth + ": a sweep folder: score it with `driftlab score` (its scores are a sweep "
                                "folder, which driftlab.open_sweep reads)");
  }
  const FileScores scores = score_files(options, false);
  return JsonValue{{"scores", scores.scores}, {"expectations", scores.verdicts}, {"passed", scores.passed}}.dump();
}

// `driftlab bench`'s in-process figure: readings a second into a Python
// estimator made from `factory`, with the quickstart's context, an estimate
// after every tenth (pipe_readings_per_second's workload, tools/external_bench.cpp).
double bench_readings_per_second(const LoadedScenario& loaded, const py::object& factory, std::size_t readings) {
  if (readings == 0 || readings > 100'000'000) throw std::invalid_argument("readings must lie in [1, 1e8]");
  const YAML::Node params(YAML::NodeType::Map);
  EstimatorContext context = estimator_context(*loaded.scenario, "bench", nullptr);
  const std::unique_ptr<PoseEstimator> estimator =
      make_python_estimator(context, factory, YamlMap(params, "(bench)", "params"), "estimator 'bench' (python)", 0.0);
  py::gil_scoped_release unlocked;
  const auto start = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (std::size_t i = 0; i < readings; ++i) {
    const auto ticks = static_cast<std::int64_t>(i) * 37;
    estimator->on_encoder({0.01 * static_cast<double>(i), ticks, ticks + 5});
    if (i % 10 == 9) sink += estimator->pose_map_base().x_m;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sink == 12345.678 ? 0.0 : static_cast<double>(readings) / seconds;
}

// The C++ answers the pipe client's pure-Python RandomStream and MapCaster
// must give bit for bit (the test suite compares them): n uniform01() draws,
// then n normal() draws of a fresh stream of the same name.
py::tuple reference_draws(std::uint64_t seed, const std::string& name, std::size_t n) {
  if (n > 10'000'000) throw std::invalid_argument("n must be at most 1e7");
  RandomStream uniform(seed, name), normal(seed, name);
  py::list u, g;
  for (std::size_t i = 0; i < n; ++i) u.append(uniform.uniform01());
  for (std::size_t i = 0; i < n; ++i) g.append(normal.normal(0.0, 1.0));
  return py::make_tuple(u, g);
}

// Each ray (x_m, y_m, angle_rad, range_m) cast in the scenario's map by the
// grid walk: its distance, or None where nothing lies within range.
py::list reference_casts(const LoadedScenario& loaded, const std::vector<std::array<double, 4>>& rays) {
  const MapRayCaster caster(build_map(loaded.scenario->world));
  py::list out;
  for (const auto& [x, y, angle, range] : rays) {
    const RayHit hit = caster.cast({x, y}, angle, range);
    out.append(hit.hit ? py::object(py::float_(hit.distance_m)) : py::object(py::none()));
  }
  return out;
}

// driftlab's C++ errors as the module's Python ones (driftlab/_errors.py).
void translate_errors() {
  py::register_exception_translator([](std::exception_ptr thrown) {
    if (!thrown) return;
    try {
      std::rethrow_exception(thrown);
    } catch (const ConfigError& e) {
      const py::object type = py::module_::import("driftlab._errors").attr("ConfigError");
      const SourcePosition& w = e.where();
      PyErr_SetObject(type.ptr(), type(e.what(), w.file, w.line, w.column, e.message()).ptr());
    } catch (const EstimatorFailure& e) {
      const py::object type = py::module_::import("driftlab._errors").attr("EstimatorError");
      const py::object error = type(e.what(), e.estimator(), e.log());
      const py::object cause = take_python_error();
      if (!cause.is_none()) error.attr("__cause__") = cause;
      PyErr_SetObject(type.ptr(), error.ptr());
    } catch (const RunInterrupted&) {
      const py::object cause = take_python_error();
      if (!cause.is_none()) {
        PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(cause.ptr())), cause.ptr());
      } else {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
      }
    }
  });
}

}  // namespace

PYBIND11_MODULE(_driftlab, m) {
  m.doc() = "driftlab's C++ under the Python module driftlab (use driftlab, not this)";
  py::module_::import("numpy");
  // A vector-path cap that names none would otherwise be run past unread, as the command line refuses it.
  if (const std::string cap = simd_cap_error(); !cap.empty()) throw py::value_error("driftlab: " + cap);
  translate_errors();
  set_python_estimator_maker(make_named_python);
  // Installed (PREFIX/lib/python3/dist-packages/driftlab/), its data are PREFIX's, not python3's prefix's.
  Dl_info self{};
  if (::dladdr(reinterpret_cast<void*>(&check_signals), &self) != 0 && self.dli_fname) {
    use_prefix_of_python_module(self.dli_fname);
  }

  py::class_<LoadedScenario>(m, "LoadedScenario")
      .def_property_readonly("facts", &scenario_facts)
      .def_readonly("path", &LoadedScenario::path)
      .def_readonly("overrides", &LoadedScenario::overrides);

  m.def("version", [] { return std::string(driftlab_version()) + " (" + driftlab_revision() + ")"; });
  m.def(
      "load_scenario",
      [](const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides,
         std::optional<std::uint64_t> seed) {
        LoadedScenario loaded;
        loaded.scenario = std::make_shared<const Scenario>(load_scenario(path, seed, scenario_overrides(overrides)));
        loaded.path = loaded.scenario->source_file;
        loaded.overrides = overrides;
        return loaded;
      },
      py::arg("path"), py::arg("overrides"), py::arg("seed"));
  py::class_<ScoreCommandOptions> score_options(m, "ScoreOptions");
  score_options
      .def(py::init<>())
      .def_readwrite("truth", &ScoreCommandOptions::truth)
      .def_readwrite("estimates", &ScoreCommandOptions::estimates)
      .def_readwrite("format", &ScoreCommandOptions::format)
      .def_readwrite("align", &ScoreCommandOptions::align)
      .def_readwrite("delta_unit", &ScoreCommandOptions::delta_unit)
      .def_readwrite("expect_file", &ScoreCommandOptions::expect_file)
      .def_readwrite("truth_topic", &ScoreCommandOptions::truth_topic)
      .def_readwrite("truth_tf", &ScoreCommandOptions::truth_tf)
      .def_readwrite("topics", &ScoreCommandOptions::topics)
      .def_readwrite("name", &ScoreCommandOptions::name)
      .def_readwrite("localizes", &ScoreCommandOptions::localizes)
      .def_readwrite("junit_file", &ScoreCommandOptions::junit_file);
  def_setting(score_options, "max_difference_s", &ScoreSettings::max_difference_s);
  def_setting(score_options, "offset_s", &ScoreSettings::offset_s);
  def_setting(score_options, "offset_search_s", &ScoreSettings::offset_search_s);
  def_setting(score_options, "interpolate", &ScoreSettings::interpolate);
  def_setting(score_options, "truth_max_gap_s", &ScoreSettings::truth_max_gap_s);
  def_setting(score_options, "delta", &ScoreSettings::rpe_delta);
  def_setting(score_options, "segment_m", &ScoreSettings::rpe_segment_m);
  m.def("score", [](const ScoreCommandOptions& options) {
    py::gil_scoped_release unlocked;
    return score_binding(options);
  }, py::arg("options"));
  m.def("reference_draws", &reference_draws, py::arg("seed"), py::arg("name"), py::arg("n"));
  m.def("reference_casts", &reference_casts, py::arg("scenario"), py::arg("rays"));
  m.def("bench_readings_per_second", &bench_readings_per_second, py::arg("scenario"), py::arg("factory"),
        py::arg("readings"));
  m.def("run", &run_binding, py::arg("scenario"), py::arg("estimators"), py::arg("out"), py::arg("allow_large"));
  m.def("replay", &replay_binding, py::arg("config"), py::arg("estimators"), py::arg("out"), py::arg("allow_large"));
  m.def(
      "sweep",
      [](const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides, const std::string& seeds,
         const std::vector<std::string>& grid, int workers, const std::string& out, bool check, bool resume,
         bool allow_large, const std::string& junit, const py::list& estimators) {
        return sweep_binding({path, overrides, seeds, grid, workers, out, check, resume, allow_large, junit}, estimators);
      },
      py::arg("path"), py::arg("overrides"), py::arg("seeds"), py::arg("grid"), py::arg("workers"), py::arg("out"),
      py::arg("check"), py::arg("resume"), py::arg("allow_large"), py::arg("junit"), py::arg("estimators"));
}
