# SPDX-License-Identifier: Apache-2.0
"""driftlab from Python: run, sweep and score scenarios from pytest or a notebook.

    import driftlab

    scenario = driftlab.load_scenario("quickstart", overrides={"duration_s": 30}, seed=3)
    result = driftlab.run(scenario)                  # the command line's run, in this process
    result.hash_hex                                  # the same hash as `driftlab run --seed 3`
    result.estimates["gaussian"].poses               # (N, 3) NumPy array: x_m, y_m, theta_rad
    result.metrics["gaussian"]["ate_rmse_m"]

    class StandStill(driftlab.Estimator):            # the pipe client's interface
        def estimate(self):
            return self.hello.start

    result = driftlab.run("quickstart", estimators={"still": StandStill})
    sweep = driftlab.sweep("quickstart", seeds=range(1, 11), estimators={"still": StandStill})
    sweep.passed, sweep.verdicts

Estimators written in Python run in-process: a subclass of
driftlab.Estimator (driftlab_estimator.Estimator, so one class also serves
over the pipe), given to run(), sweep() or replay() by name, or named in a
scenario as `type: python, module: my_filter, class: MyFilter`. The
interpreter's lock is held only while Python code runs. Errors: ConfigError
(bad input, the command line's exit 2: file, line, column), EstimatorError
(an estimator failed the run; a Python estimator's exception is its
__cause__), TypeError (a wrong type in estimators= or overrides=, naming the
key), KeyboardInterrupt (Ctrl-C: the run stops, a sweep's workers are
reaped, no folder is left looking finished).
"""
import json
import math
import numbers
import os
import re
import tempfile
from typing import Any, Callable, Dict, Optional, Sequence, Union

from driftlab_estimator import Estimator, Hello, ParamError, Params, Robot

from . import _driftlab
from ._errors import ConfigError, EstimatorError
from ._results import Estimate, RunResult, ScoreResult, SweepResult, Verdict, open_run, open_sweep
from ._results import _from_memory

__version__ = _driftlab.version().split(" ")[0]

__all__ = ["ConfigError", "Estimate", "Estimator", "EstimatorError", "Hello", "ParamError", "Params", "Robot",
           "RunResult", "Scenario", "ScoreResult", "SweepResult", "Verdict", "load_scenario", "open_run", "open_sweep",
           "replay", "run", "score", "sweep"]

PathLike = Union[str, "os.PathLike[str]"]
# A scenario: loaded, or its path or shipped name.
ScenarioLike = Union["Scenario", PathLike]
# estimators=: a class (or any callable taking the hello) by name, or a dict with its params.
Estimators = Dict[str, Union[Callable[[Hello], Any], Dict[str, Any]]]

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_MAX_ESTIMATORS = 64
# How long one call into a Python estimator may run in a sweep's worker before
# its run is stopped as an error (a `type: python` entry's timeout_s default, as the pipe's).
_CALL_LIMIT_S = 5.0


class Scenario:
    """A scenario loaded and validated by the command line's reader (load_scenario())."""

    def __init__(self, loaded):
        self._loaded = loaded
        facts = loaded.facts
        self.name = facts["name"]
        self.description = facts["description"]
        self.path = facts["source_file"]
        self.seed = facts["seed"]
        self.duration_s = facts["duration_s"]
        self.record_period_s = facts["record_period_s"]
        self.estimators = list(facts["estimators"])
        self.world = facts["world"]
        self.robot = facts["robot"]
        self.overrides = dict(loaded.overrides)
        self._facts = facts

    def __repr__(self):
        return f"<Scenario {self.name} ({self.path}), seed {self.seed}, {self.duration_s:g} s, estimators {self.estimators}>"


def _yaml_text(key, value):
    """An override's value as the YAML text `--set KEY=VALUE` would give."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"overrides[{key!r}]: {value!r} is not a finite number")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # quoted: a string stays a string, whatever it spells
    if isinstance(value, (list, tuple, dict)):
        try:
            return json.dumps(_plain(value, f"overrides[{key!r}]"), allow_nan=False)
        except ValueError as e:
            raise ValueError(f"overrides[{key!r}]: {e}") from None
    raise TypeError(f"overrides[{key!r}]: a {type(value).__name__} is no scenario value "
                    f"(give a number, bool, str, None, list or dict)")


def _plain(value, where):
    """A value of plain Python types (NumPy scalars and arrays become numbers and lists)."""
    if hasattr(value, "tolist"):
        value = value.tolist()
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, (list, tuple)):
        return [_plain(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise TypeError(f"{where}: key {k!r} is a {type(k).__name__}, not a str")
            out[k] = _plain(v, f"{where}[{k!r}]")
        return out
    raise TypeError(f"{where}: a {type(value).__name__} is not a number, bool, str, None, list or dict")


def _override_pairs(overrides):
    if overrides is None:
        return []
    if not isinstance(overrides, dict):
        raise TypeError(f"overrides must be a dict of dotted key to value, not a {type(overrides).__name__}")
    pairs = []
    for key, value in overrides.items():
        if not isinstance(key, str):
            raise TypeError(f"overrides: key {key!r} is a {type(key).__name__}, not a str (e.g. 'estimators.mcl.count')")
        if key == "seed":
            raise TypeError("overrides['seed']: give seed= (load_scenario) or seeds= (sweep), as the command line's --seed")
        pairs.append((key, _yaml_text(key, value)))
    return pairs


def _seed(seed):
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise TypeError(f"seed must be an int, not a {type(seed).__name__}")
    if not 0 <= int(seed) < 2 ** 64:
        raise ValueError(f"seed must lie in [0, 2^64), got {seed}")
    return int(seed)


def load_scenario(path: PathLike, overrides: Optional[Dict[str, Any]] = None, seed: Optional[int] = None) -> "Scenario":
    """The scenario at `path` (or shipped under that name: 'office_global'), loaded and validated.

    overrides: {dotted key: value} replaced before validation, as --set does
    ({'estimators.mcl.count': 2000, 'duration_s': 30}; None removes a key);
    seed: replaces the file's, as --seed does. Bad input is a ConfigError
    with file, line and column; a wrong type in overrides a TypeError naming the key.
    """
    return Scenario(_driftlab.load_scenario(os.fspath(path), _override_pairs(overrides), _seed(seed)))


def _scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return load_scenario(scenario)
    raise TypeError(f"scenario must be a Scenario (load_scenario()) or a path, not a {type(scenario).__name__}")


def _estimator_entries(estimators):
    """estimators= as (name, factory, qualname, params JSON, localizes, timeout_s) each.

    Each value is a class (or any callable taking the hello), or a dict
    {'class': cls, 'params': {...}, 'localizes': bool, 'timeout_s': s}.
    """
    if estimators is None:
        return []
    if not isinstance(estimators, dict):
        raise TypeError(f"estimators must be a dict of name to estimator class, not a {type(estimators).__name__}")
    if len(estimators) > _MAX_ESTIMATORS:
        raise ValueError(f"estimators: {len(estimators)} given, at most {_MAX_ESTIMATORS}")
    entries = []
    for name, spec in estimators.items():
        if not isinstance(name, str):
            raise TypeError(f"estimators: key {name!r} is a {type(name).__name__}, not a str")
        if not _NAME.match(name):
            raise ValueError(f"estimators[{name!r}]: a name is letters, digits and '_', not starting with a digit")
        params, localizes, timeout_s = {}, False, _CALL_LIMIT_S
        if isinstance(spec, dict):
            unknown = set(spec) - {"class", "params", "localizes", "timeout_s"}
            if unknown or "class" not in spec:
                raise TypeError(f"estimators[{name!r}]: a dict takes 'class' (required), 'params', 'localizes' and "
                                f"'timeout_s'" + (f", not {sorted(unknown)}" if unknown else ""))
            params = spec.get("params", {})
            localizes = spec.get("localizes", False)
            timeout_s = _number_in(f"estimators[{name!r}]['timeout_s']", spec.get("timeout_s", timeout_s), 1e-3, 3600.0)
            spec = spec["class"]
            if not isinstance(params, dict):
                raise TypeError(f"estimators[{name!r}]['params']: must be a dict, not a {type(params).__name__}")
            if not isinstance(localizes, bool):
                raise TypeError(f"estimators[{name!r}]['localizes']: must be a bool, not a {type(localizes).__name__}")
        if not callable(spec):
            raise TypeError(f"estimators[{name!r}]: a {type(spec).__name__} is not an estimator class "
                            f"(a driftlab.Estimator subclass, or a callable taking the hello)")
        qualname = f"{getattr(spec, '__module__', '?')}.{getattr(spec, '__qualname__', type(spec).__name__)}"
        params_json = json.dumps(_plain(params, f"estimators[{name!r}]['params']"), allow_nan=False)
        entries.append((name, spec, qualname, params_json, localizes, timeout_s))
    return entries


def _out(out):
    return "" if out is None else os.fspath(out)


def run(scenario: ScenarioLike, estimators: Optional[Estimators] = None, out: Optional[PathLike] = None,
        allow_large: bool = False) -> RunResult:
    """Runs the scenario (a Scenario, or a path or name) here, as `driftlab run` does.

    estimators: {name: class} (or {name: {'class': cls, 'params': {...},
    'localizes': bool, 'timeout_s': a call's limit in a sweep}}) run
    in-process beside the scenario's own; one of a scenario estimator's
    name takes its place. out: a run folder to write,
    as the command line's (a failed run writes OUT.failed with the
    traceback). Returns a RunResult; the same scenario and seed give the
    command line's hash. Raises ConfigError, EstimatorError, TypeError, or
    ValueError for a run over the cost limits without allow_large.
    """
    scenario = _scenario(scenario)
    d = _driftlab.run(scenario._loaded, _estimator_entries(estimators), _out(out), bool(allow_large))
    return _from_memory(d, _out(out) or None)


def replay(config: PathLike, estimators: Optional[Estimators] = None, out: Optional[PathLike] = None,
           allow_large: bool = False) -> RunResult:
    """Replays a recorded log (a replay config's path) through its estimators and these, as `driftlab replay`."""
    if not isinstance(config, (str, os.PathLike)):
        raise TypeError(f"config must be a replay config's path, not a {type(config).__name__}")
    d = _driftlab.replay(os.fspath(config), _estimator_entries(estimators), _out(out), bool(allow_large))
    return _from_memory(d, _out(out) or None)


def _seeds_text(seeds):
    if seeds is None:
        return ""
    if isinstance(seeds, str):
        return seeds  # as --seeds: "1..20", "1,5,9", "auto", "auto:100"
    if isinstance(seeds, numbers.Integral) and not isinstance(seeds, bool):
        return f"1..{int(seeds)}"
    if isinstance(seeds, range) and seeds.step == 1 and len(seeds) > 0:
        return f"{seeds.start}..{seeds.stop - 1}"
    try:
        values = [_seed(s) for s in seeds]
    except TypeError:
        raise TypeError(f"seeds must be a count, a range, a list of ints or --seeds text, not a {type(seeds).__name__}") from None
    if not values:
        raise ValueError("seeds: none given")
    return ",".join(str(s) for s in values)


def _grid_axes(grid):
    if grid is None:
        return []
    if not isinstance(grid, dict):
        raise TypeError(f"grid must be a dict of dotted key to a list of values, not a {type(grid).__name__}")
    axes = []
    for key, values in grid.items():
        if not isinstance(key, str):
            raise TypeError(f"grid: key {key!r} is a {type(key).__name__}, not a str")
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            raise TypeError(f"grid[{key!r}]: must be a list of values, not a {type(values).__name__}")
        texts = [_yaml_text(key, v) for v in values]
        if not texts:
            raise ValueError(f"grid[{key!r}]: no values")
        if any("," in t for t in texts):
            raise ValueError(f"grid[{key!r}]: a value holding ',' cannot be a grid value (give it with overrides=)")
        axes.append(f"{key}=" + ",".join(texts))
    return axes


def sweep(scenario: ScenarioLike, seeds: Union[None, int, str, range, Sequence[int]] = None,
          grid: Optional[Dict[str, Sequence[Any]]] = None, workers: Optional[int] = None, out: Optional[PathLike] = None,
          estimators: Optional[Estimators] = None, check: bool = False, resume: bool = False,
          allow_large: bool = False, junit: Optional[PathLike] = None) -> SweepResult:
    """Sweeps the scenario over seeds (and a grid), as `driftlab sweep` does, in worker processes forked from here.

    seeds: a count (1..N), a range, a list, or --seeds text ('1..20',
    'auto'); default the scenario's expect_sweep.seeds, else 1..10. grid:
    {dotted key: [values]} (--grid). workers: processes (default every
    core). out: the sweep folder (default a temporary one, kept: its path is
    the result's folder). estimators: as run()'s, made in each worker.
    check: judge expect_sweep (an error without bounds); the verdicts are
    the result's either way. Returns a SweepResult.
    """
    scenario = _scenario(scenario)
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or not 1 <= workers <= 1024):
        raise ValueError(f"workers must be an int from 1 to 1024, got {workers!r}")
    if check and not scenario._facts["has_sweep_bounds"]:
        raise ValueError(f"check=True: {scenario.path} states no expect_sweep bounds to check")
    arguments = (list(scenario._loaded.overrides), _seeds_text(seeds), _grid_axes(grid), int(workers or 0))
    entries = _estimator_entries(estimators)
    folder = _out(out) or os.path.join(tempfile.mkdtemp(prefix=f"driftlab-{scenario.name}-"), "sweep")
    try:
        code = _driftlab.sweep(scenario.path, *arguments, folder, bool(check), bool(resume), bool(allow_large),
                               "" if junit is None else os.fspath(junit), entries)
    except KeyboardInterrupt as e:
        # As the command line says how to continue: the finished runs are kept.
        e.add_note(f"driftlab: the sweep's finished runs are kept in {folder}.partial; continue with "
                   f"driftlab.sweep(..., out={folder!r}, resume=True)")
        raise
    if code == 2:
        raise ValueError(f"driftlab sweep refused {scenario.path} (its reason is on stderr above)")
    return SweepResult(folder, code)


def _choice(name, value, allowed):
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(allowed)}, got {value!r}")
    return value


def _number_in(name, value, low, high):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, not a {type(value).__name__}")
    if not low <= float(value) <= high:
        raise ValueError(f"{name} must lie in [{low:g}, {high:g}], got {value!r}")
    return float(value)


def score(truth: PathLike, estimates: Union[PathLike, Sequence[PathLike]] = (), *, align: str = "none",
          format: str = "auto", max_difference_s: float = 0.01, offset_s: float = 0.0,
          estimate_offset_s: Optional[float] = None, interpolate: bool = False, truth_max_gap_s: float = 1.0,
          delta: float = 1.0, delta_unit: str = "frames", segment_m: float = 1.0, expect: Optional[PathLike] = None,
          truth_topic: str = "/truth", truth_tf: Optional[str] = None, topics: Sequence[str] = (),
          name: Optional[str] = None, localizes: bool = False, junit: Optional[PathLike] = None) -> ScoreResult:
    """Scores trajectories made outside driftlab against the truth, as `driftlab score` does.

    truth: a trajectory file (TUM, KITTI, CSV), a bag or a run folder (then
    its estimates, unless `estimates` names files); estimates: files or
    bags, each scored as its stem (a bag's topic's last name). The keywords
    are the command's options (align: none, origin, se2 or sim2; delta and
    delta_unit: RPE's pairs; expect: a YAML file of bounds). Returns a
    ScoreResult: scores by estimate (evo's APE and RPE statistics and
    driftlab's metrics), verdicts, passed. A sweep folder is the command's
    to score (`driftlab score SWEEP FOLDER --out OUT`, then open_sweep(OUT)).
    """
    if isinstance(estimates, (str, os.PathLike)):
        estimates = [estimates]
    options = _driftlab.ScoreOptions()
    options.truth = os.fspath(truth)
    options.estimates = [os.fspath(e) for e in estimates]
    options.format = _choice("format", format, ("auto", "tum", "kitti", "csv"))
    options.align = _choice("align", align, ("none", "origin", "se2", "sim2"))
    options.delta_unit = _choice("delta_unit", delta_unit, ("frames", "m"))
    options.max_difference_s = _number_in("max_difference_s", max_difference_s, 0.0, 1e6)
    options.offset_s = _number_in("offset_s", offset_s, -1e9, 1e9)
    if estimate_offset_s is not None:
        options.offset_search_s = _number_in("estimate_offset_s", estimate_offset_s, 1e-6, 3600.0)
    options.interpolate = bool(interpolate)
    options.truth_max_gap_s = _number_in("truth_max_gap_s", truth_max_gap_s, 1e-9, 1e6)
    options.delta = _number_in("delta", delta, 1e-9, 1e9)
    options.segment_m = _number_in("segment_m", segment_m, 1e-6, 1e6)
    options.expect_file = "" if expect is None else os.fspath(expect)
    options.truth_topic = truth_topic
    options.truth_tf = truth_tf or ""
    options.topics = list(topics)
    options.name = name or ""
    options.localizes = bool(localizes)
    options.junit_file = "" if junit is None else os.fspath(junit)
    return ScoreResult(json.loads(_driftlab.score(options)))
