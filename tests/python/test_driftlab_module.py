# SPDX-License-Identifier: Apache-2.0
"""The Python module `driftlab` against the command line: the same reader, the
same hashes and metrics, Python estimators in-process as over the pipe, its
errors, its sweeps, and Ctrl-C. Run by ctest (PythonModule) with the build's
module on PYTHONPATH and DRIFTLAB_EXE the command line."""
import json
import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import driftlab

DRIFTLAB = os.environ["DRIFTLAB_EXE"]
SOURCE = os.environ["DRIFTLAB_SOURCE_DIR"]
SHORT = {"duration_s": 30}  # quickstart's first 30 s: a straight drive, then turns


def cli(*args, env=None, check=True):
    done = subprocess.run([DRIFTLAB, *args], capture_output=True, text=True, env=env, timeout=600)
    if check and done.returncode != 0:
        raise AssertionError(f"driftlab {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done


def cli_metrics(folder):
    with open(os.path.join(folder, "metrics.json")) as f:
        return json.load(f)


# A dead reckoning in Python (Eq 1.1, then the pose moved along the arc's chord):
# the same class runs in-process and, named in a scenario, over the pipe.
FILTER_MODULE = textwrap.dedent('''
    import math
    import numpy as np
    import driftlab_estimator as dl

    class PyDeadReckoning(dl.Estimator):
        def __init__(self, hello):
            super().__init__(hello)
            self.scale = hello.params.number("scale", 1.0, 0.5, 2.0)
            self.sigma = hello.params.number("sigma_m", 0.01, 0.0, 1.0)
            self.x, self.y, self.theta = hello.start
            self.last = None
            self.sonars = 0

        def on_encoder(self, t_s, left, right):
            if self.last is not None:
                ds, dtheta = self.hello.robot.increment(left - self.last[0], right - self.last[1])
                ds *= self.scale
                heading = self.theta + 0.5 * dtheta
                self.x += ds * math.cos(heading)
                self.y += ds * math.sin(heading)
                self.theta = math.atan2(math.sin(self.theta + dtheta), math.cos(self.theta + dtheta))
            self.last = (left, right)

        def on_sonar(self, t_s, transducer, range_m, max_range):
            self.sonars += 1

        def estimate(self):
            return np.array([self.x, self.y, self.theta]), np.diag([self.sigma ** 2, self.sigma ** 2, 0.01])

    class Raises(PyDeadReckoning):
        def on_encoder(self, t_s, left, right):
            if t_s > 2.0:
                self.deep(3)
            super().on_encoder(t_s, left, right)

        def deep(self, n):
            if n == 0:
                raise ValueError("the filter diverged")
            self.deep(n - 1)
''')


@pytest.fixture
def filter_module(tmp_path, monkeypatch):
    (tmp_path / "py_filters.py").write_text(FILTER_MODULE)
    monkeypatch.syspath_prepend(str(tmp_path))
    import importlib
    import py_filters
    importlib.reload(py_filters)
    return py_filters


def test_a_scenario_runs_to_the_command_lines_hash_and_metrics(tmp_path):
    scenario = driftlab.load_scenario("quickstart", overrides=SHORT, seed=3)
    assert scenario.name == "quickstart" and scenario.seed == 3 and scenario.duration_s == 30
    result = driftlab.run(scenario)
    cli("run", "quickstart", "--seed", "3", "--set", "duration_s=30", "--out", str(tmp_path / "cli"))
    expected = cli_metrics(tmp_path / "cli")
    assert result.hash_hex == expected["trajectory_hash"]
    assert result.metrics == {k: v for k, v in expected["estimators"].items()}
    assert [v.passed for v in result.verdicts] == [e["passed"] for e in expected["expectations"]]
    # 30 s at the record period of 0.1 s, both ends.
    assert result.t_s.shape == (301,) and result.truth.shape == (301, 3)
    assert result.t_s[0] == 0.0 and result.t_s[-1] == pytest.approx(30.0)
    gaussian = result.estimates["gaussian"]
    assert gaussian.poses.shape == (301, 3) and gaussian.covariances.shape == (301, 3, 3)
    assert result.estimates["dead_reckoning"].covariances is None
    # The arrays are the run folder's trajectories (written to 1e-9 m).
    read = driftlab.open_run(tmp_path / "cli")
    np.testing.assert_allclose(read.estimates["gaussian"].poses, gaussian.poses, rtol=0, atol=1e-9)
    np.testing.assert_allclose(read.truth, result.truth, rtol=0, atol=1e-9)
    assert read.hash == result.hash and read.metrics == result.metrics


def test_run_writes_the_folder_the_command_line_writes(tmp_path):
    result = driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT), out=tmp_path / "py")
    assert result.folder == str(tmp_path / "py")
    written = cli_metrics(tmp_path / "py")
    assert written["trajectory_hash"] == result.hash_hex and written["passed"] == result.passed
    assert (tmp_path / "py" / "trajectory.csv").is_file() and (tmp_path / "py" / "gaussian.tum").is_file()


def test_an_in_process_estimator_gives_what_it_gives_over_the_pipe(tmp_path, filter_module):
    entry = {"type": "python", "module": "py_filters", "class": "PyDeadReckoning", "params": {"scale": 1.0}}
    in_process = driftlab.run(driftlab.load_scenario("quickstart", overrides={**SHORT, "estimators.py_dr": entry}))
    env = dict(os.environ, PYTHONPATH=str(tmp_path))
    # Over the pipe in this python3 (its `python:`), which has NumPy.
    cli("run", "quickstart", "--set", "duration_s=30", "--set",
        "estimators.py_dr={type: python, module: py_filters, class: PyDeadReckoning, params: {scale: 1.0}, "
        f"python: {sys.executable}}}", "--out", str(tmp_path / "pipe"), env=env)
    over_pipe = cli_metrics(tmp_path / "pipe")
    assert in_process.hash_hex == over_pipe["trajectory_hash"]
    assert in_process.metrics["py_dr"] == over_pipe["estimators"]["py_dr"]
    # Given as a class, with its params: the same estimate, under another name.
    given = driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT),
                         estimators={"py_dr": {"class": filter_module.PyDeadReckoning, "params": {"scale": 1.0}}})
    assert given.hash_hex == in_process.hash_hex
    np.testing.assert_array_equal(given.estimates["py_dr"].poses, in_process.estimates["py_dr"].poses)
    # Its 3x3 NumPy covariance arrives as given; its Eq 1.1 integration is the built-in dead reckoning's to 1 mm.
    np.testing.assert_array_equal(given.estimates["py_dr"].covariances[5], np.diag([1e-4, 1e-4, 0.01]))
    error = np.abs(given.estimates["py_dr"].poses - given.estimates["dead_reckoning"].poses)
    assert error[:, :2].max() < 1e-3


def test_a_given_estimator_replaces_the_scenarios_of_its_name_and_receives_its_params(filter_module):
    result = driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT),
                          estimators={"gaussian": {"class": filter_module.PyDeadReckoning, "params": {"sigma_m": 0.5}}})
    assert list(result.estimates) == ["dead_reckoning", "dead_reckoning_arc", "gaussian", "samples"]
    assert result.estimates["gaussian"].covariances[0][0, 0] == 0.25


def test_an_exception_ends_the_run_with_its_traceback_the_estimator_and_the_call(tmp_path, filter_module):
    with pytest.raises(driftlab.EstimatorError) as caught:
        driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT),
                     estimators={"mine": filter_module.Raises}, out=tmp_path / "run")
    error = caught.value
    assert error.estimator == "mine"
    assert "estimator 'mine' (python py_filters.Raises): on_encoder at t = 2.010 s: raised ValueError: the filter diverged" in str(error)
    assert isinstance(error.__cause__, ValueError)
    assert error.log.count("in deep") == 4 and "Traceback" in error.log
    # No run folder passes for a result: the failed run's folder keeps the traceback.
    assert not (tmp_path / "run").exists()
    assert "the filter diverged" in (tmp_path / "run.failed" / "mine.log").read_text()
    assert json.loads((tmp_path / "run.failed" / "error.json").read_text())["status"] == "error"


def test_a_pose_that_is_not_finite_fails_the_run():
    class Nan(driftlab.Estimator):
        def estimate(self):
            return (math.nan, 0.0, 0.0)

    with pytest.raises(driftlab.EstimatorError,
                       match=r"estimator 'nan' \(python .*Nan\): pose_map_base at t = 0.000 s: the pose \(nan, 0, 0\) is not finite"):
        driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT), estimators={"nan": Nan})


def test_a_refused_parameter_is_a_config_error_naming_it(filter_module):
    with pytest.raises(driftlab.ConfigError, match=r"^estimators= \(Python\): estimators\.mine\.params\.scale must lie in \[0\.5, 2\], got 7$"):
        driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT),
                     estimators={"mine": {"class": filter_module.PyDeadReckoning, "params": {"scale": 7}}})
    with pytest.raises(driftlab.ConfigError, match=r"estimators\.mine\.params\.unknown_key is not a known parameter$"):
        driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT),
                     estimators={"mine": {"class": filter_module.PyDeadReckoning, "params": {"unknown_key": 1}}})


def test_a_scenario_naming_a_missing_module_or_class_is_bad_input(tmp_path):
    missing = {"type": "python", "module": "no_such_module_here", "class": "X"}
    with pytest.raises(driftlab.ConfigError, match="cannot import 'no_such_module_here'"):
        driftlab.run(driftlab.load_scenario("quickstart", overrides={**SHORT, "estimators.x": missing}))
    # The command line says the same, exit 2, over the pipe.
    done = cli("run", "quickstart", "--set", "duration_s=1", "--set",
               f"estimators.x={{type: python, module: no_such_module_here, class: X, python: {sys.executable}}}",
               "--out", str(tmp_path / "x"), check=False)
    assert done.returncode == 2 and "cannot import 'no_such_module_here'" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1, done.stderr
    with pytest.raises(driftlab.ConfigError, match=r"estimators\.x\.class must be a Python class name \(MyFilter\), got 'not a name'"):
        driftlab.load_scenario("quickstart", overrides={"estimators.x": {**missing, "class": "not a name"}})


def test_bad_input_is_a_config_error_with_its_position(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((open(os.path.join(SOURCE, "scenarios", "quickstart.yaml")).read()
                    .replace("duration_s: 140.0", "duration_s: -3")
                    .replace("../worlds/room.yaml", "room").replace("../robots/pioneer3dx.urdf", "pioneer3dx")))
    with pytest.raises(driftlab.ConfigError) as caught:
        driftlab.load_scenario(bad)
    line = next(i for i, text in enumerate(bad.read_text().splitlines(), 1) if text.startswith("duration_s"))
    assert (caught.value.file, caught.value.line, caught.value.column) == (str(bad), line, 13)
    assert "duration_s" in caught.value.message
    with pytest.raises(driftlab.ConfigError, match="overrides duration_s=-1.0"):
        driftlab.load_scenario("quickstart", overrides={"duration_s": -1.0})
    with pytest.raises(driftlab.ConfigError, match="no_such_scenario"):
        driftlab.load_scenario("no_such_scenario")


def test_wrong_types_are_type_errors_naming_the_key():
    with pytest.raises(TypeError, match=r"overrides\['duration_s'\]: a set"):
        driftlab.load_scenario("quickstart", overrides={"duration_s": {1, 2}})
    with pytest.raises(TypeError, match="overrides: key 3 is a int"):
        driftlab.load_scenario("quickstart", overrides={3: 1})
    with pytest.raises(TypeError, match=r"estimators\['mine'\]: a int is not an estimator class"):
        driftlab.run("quickstart", estimators={"mine": 5})
    with pytest.raises(TypeError, match=r"estimators\['mine'\]\['params'\]: must be a dict"):
        driftlab.run("quickstart", estimators={"mine": {"class": driftlab.Estimator, "params": [1]}})
    with pytest.raises(TypeError, match="seed must be an int"):
        driftlab.load_scenario("quickstart", seed="3")


def test_a_sweep_gives_the_command_lines_rows_and_statistics_and_runs_python_estimators(tmp_path, filter_module):
    scenario = driftlab.load_scenario("quickstart", overrides=SHORT)
    result = driftlab.sweep(scenario, seeds=3, workers=2, out=tmp_path / "py",
                            estimators={"py_dr": filter_module.PyDeadReckoning})
    assert [r["seed"] for r in result.runs] == [1, 2, 3] and not result.errors
    assert result.passed is None and result.verdicts == []  # quickstart states no expect_sweep
    # Each run's hash is the run()'s of its seed.
    for row in result.runs:
        alone = driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT, seed=row["seed"]),
                             estimators={"py_dr": filter_module.PyDeadReckoning})
        assert row["trajectory_hash"] == alone.hash_hex
        assert row["py_dr.ate_rmse_m"] == alone.metrics["py_dr"]["ate_rmse_m"]
    np.testing.assert_array_equal(result.metric("py_dr", "ate_rmse_m"),
                                  [r["py_dr.ate_rmse_m"] for r in result.runs])
    # Without the Python estimator, the statistics are the command line's sweep's.
    plain = driftlab.sweep(scenario, seeds="1..3", workers=2, out=tmp_path / "plain")
    cli("sweep", "quickstart", "--seeds", "1..3", "--set", "duration_s=30", "-j", "2", "--out", str(tmp_path / "cli"))
    assert plain.combinations == driftlab.open_sweep(tmp_path / "cli").combinations


def test_a_sweeps_gate_is_judged_as_the_command_line_judges_it(tmp_path):
    scenario = driftlab.load_scenario("corridor_tracking", overrides={"duration_s": 20})
    result = driftlab.sweep(scenario, seeds=4, workers=2, out=tmp_path / "gate", check=True)
    cli_run = cli("sweep", "corridor_tracking", "--seeds", "1..4", "--set", "duration_s=20", "-j", "2", "--check",
                  "--out", str(tmp_path / "cli"), check=False)
    assert result.exit_code == cli_run.returncode
    assert [(v.metric, v.passed) for v in result.verdicts] == \
        [(v.metric, v.passed) for v in driftlab.open_sweep(tmp_path / "cli").verdicts]
    assert len(result.verdicts) > 0


def test_an_estimator_that_raises_in_a_sweep_is_an_error_row(tmp_path, filter_module):
    result = driftlab.sweep(driftlab.load_scenario("quickstart", overrides=SHORT), seeds=2, workers=2,
                            out=tmp_path / "s", estimators={"mine": filter_module.Raises})
    assert len(result.errors) == 2 and result.exit_code == 1
    assert "the filter diverged" in result.errors[0]["status"] + str(result.errors[0].get("error", ""))


def test_a_replay_scores_as_the_command_lines_replay(tmp_path, filter_module):
    cli("run", "quickstart", "--set", "duration_s=30", "--record", "--out", str(tmp_path / "rec"))
    config = tmp_path / "rec" / "replay.yaml"
    cli("replay", str(config), "--out", str(tmp_path / "cli"))
    replayed = driftlab.replay(config)
    assert replayed.hash_hex == cli_metrics(tmp_path / "cli")["trajectory_hash"]
    with_python = driftlab.replay(config, estimators={"py_dr": filter_module.PyDeadReckoning})
    assert with_python.metrics["py_dr"]["ate_rmse_m"] < 0.2


def test_a_bridged_gaps_variance_reaches_an_in_process_estimator(tmp_path):
    # 10 Hz speeds with 0.5 s missing after t = 1 s: bridged, with the mean square error of the same bridge over
    # the gap-free stretches of its length around it (the whole log lies within 10 s), widened to a 95% interval.
    records = [(0.1 * k, 0.2 + 0.01 * (k % 3), 0.1 - 0.02 * (k % 2)) for k in range(0, 11)]
    records += [(0.1 * k, 0.3 - 0.01 * (k % 2), 0.05 + 0.01 * (k % 3)) for k in range(15, 31)]
    (tmp_path / "vel.txt").write_text("".join("%.17g %.17g %.17g\n" % r for r in records))
    (tmp_path / "replay.yaml").write_text(f"name: gap\nrobot: {SOURCE}/robots/pioneer3dx.urdf\n"
                                          "odometry: {file: vel.txt, format: velocities}\nestimators: {dead_reckoning: {}}\n")
    seen = []

    class Records(driftlab.Estimator):
        def on_odometry(self, t_s, delta_s_m, delta_theta_rad, alpha_rad, added=None):
            if added is not None:
                seen.append((t_s, added))

    driftlab.replay(tmp_path / "replay.yaml", estimators={"records": Records})
    assert len(seen) == 1 and seen[0][0] == records[11][0]
    gap = records[11][0] - records[10][0]
    errors = []
    for a in range(len(records)):
        b = next((j for j in range(a + 1, len(records)) if records[j][0] >= records[a][0] + gap), None)
        if b is None or a < 11 <= b:
            continue
        inside = [sum(0.5 * (records[j - 1][i] + records[j][i]) * (records[j][0] - records[j - 1][0]) for j in range(a + 1, b + 1))
                  for i in (1, 2)]
        errors.append([inside[i - 1] - 0.5 * (records[a][i] + records[b][i]) * (records[b][0] - records[a][0]) for i in (1, 2)])
    expected = []
    for i in (0, 1):  # the mean square, widened until ±1.96σ holds the 95th percentile of the errors' sizes
        sizes = sorted(abs(e[i]) for e in errors)
        q95 = sizes[math.ceil(0.95 * len(sizes)) - 1] / 1.959963984540054
        expected.append(max(sum(e[i] ** 2 for e in errors) / len(errors), q95 ** 2))
    assert [seen[0][1].s_m2, seen[0][1].theta_rad2] == pytest.approx(expected, rel=1e-12)
    assert seen[0][1].s_m2 > 0


INTERRUPTED = textwrap.dedent('''
    import os, sys, driftlab
    class Slow(driftlab.Estimator):
        def on_encoder(self, t_s, left, right):
            if t_s > 1.0 and not os.path.exists(sys.argv[2]):
                open(sys.argv[2], "w").close()
    scenario = driftlab.load_scenario("quickstart", overrides={"duration_s": 3000})
    try:
        if sys.argv[1] == "sweep":
            driftlab.sweep(scenario, seeds=4, workers=2, out=sys.argv[3], estimators={"slow": Slow}, allow_large=True)
        else:
            driftlab.run(scenario, estimators={"slow": Slow}, out=sys.argv[3], allow_large=True)
    except KeyboardInterrupt as e:
        print("".join(getattr(e, "__notes__", [])))
        try:
            os.waitpid(-1, os.WNOHANG)
            print("a child is left")
        except ChildProcessError:
            print("interrupted; no child left")
        sys.exit(5)
    print("finished")
''')


@pytest.mark.parametrize("what", ["run", "sweep"])
def test_ctrl_c_stops_a_run_or_sweep_and_leaves_no_folder_looking_finished(tmp_path, what):
    script = tmp_path / "interrupted.py"
    script.write_text(INTERRUPTED)
    started, out = tmp_path / "started", tmp_path / "out"
    child = subprocess.Popen([sys.executable, str(script), what, str(started), str(out)], stdout=subprocess.PIPE,
                             text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while not started.exists():
            assert child.poll() is None, "it ended before it was interrupted"
            assert time.monotonic() < deadline, "it never started"
            time.sleep(0.05)
        os.killpg(child.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole process group
        output, _ = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            os.killpg(child.pid, signal.SIGKILL)
            child.wait()
    assert child.returncode == 5 and "interrupted; no child left" in output, output
    assert not (out / "metrics.json").exists() and not (out / "sweep.json").exists()
    if what == "sweep":  # it says where its finished runs wait, as the command line does
        assert f"kept in {out}.partial" in output and "resume=True" in output


def test_score_gives_the_command_lines_scores_and_verdicts(tmp_path):
    cli("run", "quickstart", "--set", "duration_s=30", "--out", str(tmp_path / "run"))
    expect = tmp_path / "expect.yaml"
    expect.write_text("expect:\n  gaussian: {ape_translation_rmse_m: {max: 1.0}}\n  dead_reckoning: {ate_rmse_m: {max: 1e-6}}\n")
    run_folder = tmp_path / "run"
    estimates = [run_folder / "gaussian.tum", run_folder / "dead_reckoning.tum"]
    scored = driftlab.score(run_folder / "truth.tum", estimates, align="se2", expect=expect)
    done = cli("score", str(run_folder / "truth.tum"), *map(str, estimates), "--align", "se2", "--expect", str(expect),
               "--json", check=False)
    summary = json.loads(done.stdout)
    assert done.returncode == 1 and scored.passed is False
    assert scored.scores == {s["name"]: s for s in summary["scores"]}
    assert [(v.estimator, v.metric, v.passed) for v in scored.verdicts] == \
        [(v["estimate"], v["metric"], v["passed"]) for v in summary["expectations"]]
    with pytest.raises(ValueError, match="align must be one of none, origin, se2, sim2, got 'affine'"):
        driftlab.score(run_folder / "truth.tum", estimates, align="affine")
    with pytest.raises(driftlab.ConfigError, match="no_such.tum"):
        driftlab.score(run_folder / "truth.tum", [tmp_path / "no_such.tum"])


def test_the_hellos_random_stream_draws_what_a_plugins_context_draws():
    import driftlab_estimator
    for seed, name in ((1, "estimator/mine"), (2 ** 64 - 1, "estimator/mine/motion"), (0, "")):
        uniform_reference, normal_reference = driftlab._driftlab.reference_draws(seed, name, 700)  # past one twist (312)
        uniform = driftlab_estimator.RandomStream(seed, name)
        normal = driftlab_estimator.RandomStream(seed, name)
        assert [uniform.uniform01() for _ in range(700)] == uniform_reference
        assert [normal.normal() for _ in range(700)] == normal_reference


def test_the_hellos_map_casts_as_driftlabs_ray_caster(filter_module):
    scenario = driftlab.load_scenario("office_global")
    seen = {}

    class Caster(driftlab.Estimator):
        def __init__(self, hello):
            super().__init__(hello)
            seen["map"] = hello.map
            seen["stream"] = hello.random_stream("rays")

    driftlab.run(driftlab.load_scenario("office_global", overrides={"duration_s": 0.2}), estimators={"c": Caster})
    caster, stream = seen["map"], seen["stream"]
    assert len(caster.segments) > 100
    rays = [(stream.uniform01() * 30 - 5, stream.uniform01() * 20 - 5, stream.uniform01() * 6.3, 8.0) for _ in range(2000)]
    reference = driftlab._driftlab.reference_casts(scenario._loaded, rays)
    assert [caster.cast(*ray) for ray in rays] == reference
    assert sum(r is not None for r in reference) > 500 and sum(r is None for r in reference) > 50


def test_a_folder_of_the_users_is_refused_before_the_run_and_left_as_it_was(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("my notes")
    with pytest.raises(RuntimeError, match="mine"):
        driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT), out=mine)
    assert os.listdir(mine) == ["notes.txt"] and (mine / "notes.txt").read_text() == "my notes"


def test_a_call_that_never_returns_is_its_runs_error_in_a_sweep_and_the_sweep_ends(tmp_path):
    class Hangs(driftlab.Estimator):
        def on_encoder(self, t_s, left_ticks, right_ticks):
            while t_s > 1.0:
                pass

    result = driftlab.sweep(driftlab.load_scenario("quickstart", overrides=SHORT), seeds=2, workers=2, out=tmp_path / "s",
                            estimators={"hangs": {"class": Hangs, "timeout_s": 0.5}})
    assert len(result.errors) == 2 and result.exit_code == 1
    assert all("on_encoder" in r["status"] and "hangs" in r["status"] for r in result.errors), result.errors


def test_params_arrive_as_given_a_string_stays_a_string():
    seen = {}

    class Reads(driftlab.Estimator):
        def __init__(self, hello):
            super().__init__(hello)
            seen["flag"] = hello.params.string("flag")
            seen["gain"] = hello.params.number("gain")
            seen["nested"] = hello.params.map("nested").integer("n")

    driftlab.run(driftlab.load_scenario("quickstart", overrides={"duration_s": 0.2}),
                 estimators={"r": {"class": Reads, "params": {"flag": "true", "gain": np.float64(0.25), "nested": {"n": 3}}}})
    assert seen == {"flag": "true", "gain": 0.25, "nested": 3}


def test_runs_from_two_threads_take_turns_and_each_gives_its_hash(filter_module):
    import threading
    expected = {seed: driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT, seed=seed),
                                   estimators={"py_dr": filter_module.PyDeadReckoning}).hash_hex for seed in (1, 2)}
    got = {}

    def one(seed):
        got[seed] = driftlab.run(driftlab.load_scenario("quickstart", overrides=SHORT, seed=seed),
                                 estimators={"py_dr": filter_module.PyDeadReckoning}).hash_hex

    threads = [threading.Thread(target=one, args=(seed,)) for seed in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=300)
    assert got == expected and expected[1] != expected[2]


def test_a_grid_sweeps_each_combination_as_the_command_lines_grid(tmp_path):
    grid = {"encoders.wheel_noise_m2_per_m": [1e-6, 4e-6]}
    result = driftlab.sweep(driftlab.load_scenario("quickstart", overrides=SHORT), seeds=2, grid=grid, workers=2,
                            out=tmp_path / "py")
    cli("sweep", "quickstart", "--seeds", "1..2", "--set", "duration_s=30", "--grid",
        "encoders.wheel_noise_m2_per_m=1e-06,4e-06", "-j", "2", "--out", str(tmp_path / "cli"))
    assert len(result.combinations) == 2 and len(result.runs) == 4
    assert result.combinations == driftlab.open_sweep(tmp_path / "cli").combinations
    with pytest.raises(TypeError, match=r"grid\['duration_s'\]: must be a list of values, not a str"):
        driftlab.sweep("quickstart", grid={"duration_s": "10,20"})
