// SPDX-License-Identifier: Apache-2.0
#include "tools/python/python_estimator.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include <pybind11/numpy.h>

#include "sim/external/checked_estimator.h"
#include "sim/external/pipe_protocol.h"

namespace py = pybind11;

namespace driftlab {

namespace {

// Never destroyed: at the interpreter's exit no lock may be had to let it go.
py::object& kept_error() {
  static auto* error = new py::object();
  return *error;
}

// Whether `instance`'s class leaves `method` as driftlab_estimator.Estimator has it (a call that does nothing).
bool inherited(const py::object& instance, const py::object& base, const char* method) {
  if (!py::hasattr(base, method) || !py::hasattr(instance, method)) return false;
  return py::type::of(instance).attr(method).is(base.attr(method));
}

class PythonEstimator final : public PoseEstimator {
 public:
  PythonEstimator(const EstimatorContext& context, const py::object& factory, const YamlMap& params, std::string label)
      : name_(context.name), label_(std::move(label)) {
    const py::module_ client = py::module_::import("driftlab_estimator");
    const py::module_ json = py::module_::import("json");
    std::string params_json;
    try {
      params_json = yaml_to_json(params.node());
    } catch (const std::runtime_error& e) {
      params.fail("", e.what());
    }
    std::string hello_line;
    append_hello(1, context, params_json, &hello_line);
    doing_ = "the hello";
    try {
      const py::object hello = client.attr("Hello")(json.attr("loads")(hello_line));
      instance_ = factory(hello);
      hello.attr("params").attr("finish")();
    } catch (py::error_already_set& e) {
      if (e.matches(client.attr("ParamError"))) {
        const std::string param = py::str(e.value().attr("param"));
        const std::string message = py::str(e.value().attr("message"));
        if (!param.empty() && params.has(param)) params.fail(param, message);
        params.fail("", "refused by the estimator: " + (param.empty() ? "" : param + ": ") + message);
      }
      fail(e);
    }
    const py::object base = client.attr("Estimator");
    // The base class's on_encoder, on_sonar and on_laser_scan do nothing: not called (its on_odometry may call on_encoder).
    const bool skip_encoder = inherited(instance_, base, "on_encoder");
    if (!skip_encoder) on_encoder_ = instance_.attr("on_encoder");
    if (!(skip_encoder && inherited(instance_, base, "on_odometry"))) on_odometry_ = client.attr("_odometry_caller")(instance_);
    increment_variance_ = client.attr("IncrementVariance");
    if (!inherited(instance_, base, "on_sonar")) on_sonar_ = instance_.attr("on_sonar");
    if (!inherited(instance_, base, "on_laser_scan")) on_laser_scan_ = instance_.attr("on_laser_scan");
    estimate_ = instance_.attr("estimate");
    answer_ = client.attr("_answer");
  }

  ~PythonEstimator() override {
    py::gil_scoped_acquire lock;
    for (py::object* o : {&instance_, &on_encoder_, &on_odometry_, &on_sonar_, &on_laser_scan_, &estimate_, &answer_,
                          &increment_variance_}) {
      *o = py::object();
    }
  }

  const std::string& name() const override { return name_; }

  void on_encoder(const EncoderReading& reading) override {
    after_reading(reading.t_s);
    if (!on_encoder_) return;
    call("on_encoder", [&] { on_encoder_(reading.t_s, reading.left_ticks, reading.right_ticks); });
  }

  void on_odometry(double t_s, const OdometryIncrement& raw) override {
    after_reading(t_s);
    if (!on_odometry_) return;
    call("on_odometry", [&] {
      const py::object added = raw.added.is_zero() ? py::none()
                                                   : increment_variance_(raw.added.s_m2, raw.added.theta_rad2, raw.added.s_theta_m_rad);
      on_odometry_(t_s, raw.delta_s_m, raw.delta_theta_rad, raw.alpha_rad, added);
    });
  }

  void on_sonar(const SonarReading& reading) override {
    after_reading(reading.t_s);
    if (!on_sonar_) return;
    call("on_sonar", [&] { on_sonar_(reading.t_s, reading.transducer, reading.range_m, reading.max_range); });
  }

  void on_laser_scan(const LaserScan& scan) override {
    after_reading(scan.t_s);
    if (!on_laser_scan_) return;
    call("on_laser_scan", [&] {
      py::array_t<double> ranges(static_cast<py::ssize_t>(scan.ranges_m.size()));
      double* out = ranges.mutable_data();
      for (std::size_t b = 0; b < scan.ranges_m.size(); ++b) out[b] = static_cast<double>(scan.ranges_m[b]);
      on_laser_scan_(scan.t_s, ranges);
    });
  }

  Pose2 pose_map_base() const override {
    ask();
    return pose_;
  }

  std::optional<Eigen::Matrix3d> covariance_map() const override {
    ask();
    return covariance_;
  }

  // What it printed is the user's console's; flushed, since a sweep's worker ends with _exit.
  std::string diagnostics() const override {
    py::gil_scoped_acquire lock;
    try {
      const py::module_ sys = py::module_::import("sys");
      for (const char* stream : {"stdout", "stderr"}) {
        const py::object s = sys.attr(stream);
        if (!s.is_none() && py::hasattr(s, "flush")) s.attr("flush")();
      }
    } catch (py::error_already_set&) {
      // A closed stream is no fault of the run's.
    }
    return {};
  }

 private:
  void after_reading(double t_s) {
    t_s_ = t_s;
    answered_ = false;
  }

  template <typename Body>
  void call(const char* what, Body&& body) const {
    py::gil_scoped_acquire lock;
    doing_ = what;
    try {
      body();
    } catch (py::error_already_set& e) {
      fail(e);
    }
  }

  void ask() const {
    if (answered_) return;
    call("estimate", [&] {
      const py::object message = answer_(0, estimate_());
      const py::list pose = message["pose"];
      if (pose.size() != 3) bad_answer("a pose of " + std::to_string(pose.size()) + " numbers, not 3 (x_m, y_m, theta_rad)");
      pose_ = Pose2{pose[0].cast<double>(), pose[1].cast<double>(), pose[2].cast<double>()};
      covariance_.reset();
      const py::dict fields = message;
      if (fields.contains("covariance")) {
        const py::list c = fields["covariance"];
        if (c.size() != 9) bad_answer("a covariance of " + std::to_string(c.size()) + " numbers, not 9 (3 rows of 3)");
        Eigen::Matrix3d m;
        for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = c[static_cast<std::size_t>(i)].cast<double>();
        covariance_ = m;
      }
    });
    answered_ = true;
  }

  [[noreturn]] void bad_answer(const std::string& what) const {
    throw EstimatorFailure(where() + "answered " + what, name_, {});
  }

  std::string where() const {
    char at[64];
    std::snprintf(at, sizeof at, " at t = %.3f s: ", t_s_);
    return label_ + ": " + doing_ + at;
  }

  // Ctrl-C passes through as such; any other exception ends the run with its traceback.
  [[noreturn]] void fail(py::error_already_set& e) const {
    if (e.matches(PyExc_KeyboardInterrupt)) {
      keep_python_error(py::reinterpret_borrow<py::object>(e.value()));
      throw RunInterrupted();
    }
    std::string traceback;
    std::string last = py::str(e.value());
    try {
      const py::object format = py::module_::import("traceback").attr("format_exception");
      for (const py::handle line : format(e.type(), e.value(), e.trace())) traceback += py::str(line).cast<std::string>();
      last = py::str(py::type::of(e.value()).attr("__name__")).cast<std::string>() + ": " + last;
    } catch (py::error_already_set&) {
      traceback = last;
    }
    keep_python_error(py::reinterpret_borrow<py::object>(e.value()));
    throw EstimatorFailure(where() + "raised " + last, name_, traceback);
  }

  std::string name_, label_;
  py::object instance_, on_encoder_, on_odometry_, on_sonar_, on_laser_scan_, estimate_, answer_, increment_variance_;
  double t_s_ = 0.0;
  mutable std::string doing_;
  mutable bool answered_ = false;
  mutable Pose2 pose_;
  mutable std::optional<Eigen::Matrix3d> covariance_;
};

}  // namespace

SharedPyObject share_py_object(py::object object) {
  return SharedPyObject(new py::object(std::move(object)), [](py::object* o) {
    py::gil_scoped_acquire lock;
    delete o;
  });
}

std::unique_ptr<PoseEstimator> make_python_estimator(const EstimatorContext& context, const py::object& factory,
                                                     const YamlMap& params, const std::string& label, double call_limit_s) {
  auto estimator = std::make_unique<PythonEstimator>(context, factory, params, label);
  return std::make_unique<CheckedEstimator>(context.name, label, std::move(estimator), call_limit_s);
}

py::object take_python_error() {
  py::object error = std::move(kept_error());
  kept_error() = py::object();
  return error ? error : py::none();
}

void keep_python_error(py::object error) { kept_error() = std::move(error); }

}  // namespace driftlab
