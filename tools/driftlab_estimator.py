# SPDX-License-Identifier: Apache-2.0
"""driftlab's pipe protocol (version 1) for estimators written in Python.

driftlab starts the program named by a scenario's `type: process` estimator
and talks to it over stdin and stdout, one JSON object a line. This module
does the talking: an estimator is a class with on_encoder, on_odometry,
on_sonar, on_laser_scan and estimate, and the program ends with serve(MyEstimator).

    import driftlab_estimator as dl

    class StandStill(dl.Estimator):
        def estimate(self):
            return self.hello.start          # (x_m, y_m, theta_rad)

    dl.serve(StandStill)

Readings come in time order. estimate() is called at every record instant and
returns (x, y, theta) in the map frame, or ((x, y, theta), covariance) with
the covariance of (x, y, theta) as 3 rows of 3 or 9 numbers, row-major.
Write diagnostics to stderr (driftlab keeps it in the run folder as
<estimator>.log): stdout is the protocol's. Standard library only. The
python3-driftlab package installs it where Debian's python3 imports it, and
driftlab puts its folder on its programs' PYTHONPATH too. Run as a program, `python3 -m driftlab_estimator MODULE:CLASS` serves that
class (what a scenario's `type: python` entry runs over the pipe); with no
argument, an estimator that reports the start pose (the bench's do-nothing
client). The Python module `driftlab` runs the same classes in-process.
"""
import collections
import importlib
import inspect
import json
import math
import sys

PROTOCOL = 1

__all__ = ["PROTOCOL", "Estimator", "Hello", "IncrementVariance", "MapCaster", "ParamError", "Params", "RandomStream",
           "Robot", "import_estimator", "serve"]

# The covariance of (delta_s_m, delta_theta_rad) a motion carries beyond the estimator's own error model:
# a gap in a velocity log bridged from the speeds either side. Units m², rad², m·rad.
IncrementVariance = collections.namedtuple("IncrementVariance", ["s_m2", "theta_rad2", "s_theta_m_rad"])


class ParamError(Exception):
    """A parameter the estimator refuses: driftlab reports it at that key of the config (exit 2)."""

    def __init__(self, param, message):
        super().__init__(f"{param}: {message}" if param else message)
        self.param = param
        self.message = message


class Params:
    """The estimator's `params:` with typed, bounded reads; finish() refuses keys never read."""

    def __init__(self, values, path=""):
        if not isinstance(values, dict):
            raise ParamError(path, "must be a map")
        self._values = values
        self._path = path
        self._read = set()
        self._nested = []

    def _key(self, key):
        return f"{self._path}.{key}" if self._path else key

    def has(self, key):
        return key in self._values

    def number(self, key, default=None, min_value=-math.inf, max_value=math.inf):
        self._read.add(key)
        if key not in self._values:
            if default is None:
                raise ParamError(self._key(key), "is required")
            return float(default)
        value = self._values[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ParamError(self._key(key), f"must be a finite number, got {value!r}")
        if not min_value <= value <= max_value:
            raise ParamError(self._key(key), f"must lie in [{min_value:g}, {max_value:g}], got {value:g}")
        return float(value)

    def integer(self, key, default=None, min_value=-(2 ** 63), max_value=2 ** 63 - 1):
        self._read.add(key)
        if key not in self._values:
            if default is None:
                raise ParamError(self._key(key), "is required")
            return int(default)
        value = self._values[key]
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParamError(self._key(key), f"must be an integer, got {value!r}")
        if not min_value <= value <= max_value:
            raise ParamError(self._key(key), f"must lie in [{min_value}, {max_value}], got {value}")
        return value

    def boolean(self, key, default):
        self._read.add(key)
        value = self._values.get(key, default)
        if not isinstance(value, bool):
            raise ParamError(self._key(key), f"must be true or false, got {value!r}")
        return value

    def string(self, key, default=None, allowed=()):
        self._read.add(key)
        value = self._values.get(key, default)
        if value is None:
            raise ParamError(self._key(key), "is required")
        if not isinstance(value, str):
            raise ParamError(self._key(key), f"must be a string, got {value!r}")
        if allowed and value not in allowed:
            raise ParamError(self._key(key), f"must be one of {', '.join(allowed)}, got {value!r}")
        return value

    def map(self, key):
        self._read.add(key)
        nested = Params(self._values.get(key, {}), self._key(key))
        self._nested.append(nested)
        return nested

    def finish(self):
        for key in self._values:
            if key not in self._read:
                raise ParamError(self._key(key), "is not a known parameter")
        for nested in self._nested:
            nested.finish()


_MASK64 = (1 << 64) - 1


def _splitmix64(x):
    x = (x + 0x9E3779B97F4A7C15) & _MASK64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _MASK64
    return x ^ (x >> 31)


def _derive_seed(scenario_seed, name):
    """driftlab's seed of a named stream: FNV-1a of the name, mixed with the run's seed by SplitMix64."""
    h = 0xCBF29CE484222325
    for byte in name.encode():
        h = ((h ^ byte) * 0x100000001B3) & _MASK64
    return _splitmix64(_splitmix64(scenario_seed) ^ h)


class RandomStream:
    """A named random stream, the draws of driftlab's own (a plugin's context.random_stream()) bit for bit:
    a 64-bit Mersenne Twister seeded from (the run's seed, the name), uniform01() of its top 53 bits and
    normal() by Marsaglia's polar method. Pure Python: about a microsecond a draw."""

    def __init__(self, scenario_seed, name):
        state = [_derive_seed(scenario_seed, name)]
        for i in range(1, 312):
            previous = state[-1]
            state.append((6364136223846793005 * (previous ^ (previous >> 62)) + i) & _MASK64)
        self._state = state
        self._index = 312
        self._spare = None

    def _twist(self):
        state = self._state
        for i in range(312):
            x = (state[i] & 0xFFFFFFFF80000000) | (state[(i + 1) % 312] & 0x7FFFFFFF)
            state[i] = state[(i + 156) % 312] ^ (x >> 1) ^ (0xB5026F5AA96619E9 if x & 1 else 0)
        self._index = 0

    def next_u64(self):
        if self._index >= 312:
            self._twist()
        y = self._state[self._index]
        self._index += 1
        y ^= (y >> 29) & 0x5555555555555555
        y ^= (y << 17) & 0x71D67FFFEDA60000
        y ^= (y << 37) & 0xFFF7EEE000000000
        return (y ^ (y >> 43)) & _MASK64

    def uniform01(self):
        """Uniform in [0, 1), 53 random bits."""
        return (self.next_u64() >> 11) * (1.0 / 9007199254740992.0)

    def normal(self, mean=0.0, stddev=1.0):
        """Normal with the given mean and standard deviation (two a pair, the spare kept for the next call)."""
        if self._spare is not None:
            spare, self._spare = self._spare, None
            return mean + stddev * spare
        while True:
            u = 2.0 * self.uniform01() - 1.0
            v = 2.0 * self.uniform01() - 1.0
            s = u * u + v * v
            if 0.0 < s < 1.0:
                break
        factor = math.sqrt(-2.0 * math.log(s) / s)
        self._spare = v * factor
        return mean + stddev * u * factor


class MapCaster:
    """Ray casting in the map's segments (the notes' sonar model's d, §5.4), as driftlab's own ray caster
    answers it, bit for bit: the same arithmetic in the same order over every segment."""

    def __init__(self, segments):
        self.segments = [tuple(float(v) for v in s) for s in segments]

    def cast(self, x_m, y_m, angle_rad, range_m):
        """Distance along the ray from (x_m, y_m) at angle_rad (map frame) to the first surface within range_m, or None."""
        dx, dy = math.cos(angle_rad), math.sin(angle_rad)
        nearest = None
        for x0, y0, x1, y1 in self.segments:
            ex, ey = x1 - x0, y1 - y0
            denominator = dx * ey - dy * ex
            if abs(denominator) < 1e-15:
                continue  # parallel: a grazing ray sees the neighbouring edges
            wx, wy = x0 - x_m, y0 - y_m
            t = (wx * ey - wy * ex) / denominator
            u = (wx * dy - wy * dx) / denominator
            if t < 0.0 or t > range_m or u < 0.0 or u > 1.0:
                continue
            if nearest is None or t < nearest:
                nearest = t
        return nearest


class Robot:
    """The robot as the hello describes it: drive geometry (Eq 1.1), sonar mounts and the laser."""

    def __init__(self, robot):
        self.wheel_radius_m = robot["wheel_radius_m"]
        self.wheel_separation_m = robot["wheel_separation_m"]
        self.ticks_per_wheel_rev = robot["ticks_per_wheel_rev"]
        self.left_wheel_scale = robot["left_wheel_scale"]
        self.right_wheel_scale = robot["right_wheel_scale"]
        self.sonars = [(s["x_m"], s["y_m"], s["theta_rad"]) for s in robot["sonars"]]
        self.sonar_fires = robot["sonar_fires"]
        self.sonar_max_range_m = robot["sonar_max_range_m"]
        self.sonar_min_range_m = robot["sonar_min_range_m"]
        self.sonar_cone_half_angle_rad = robot["sonar_cone_half_angle_rad"]
        # The laser, or None: pose (x, y, theta) in base_link, beams counter-clockwise
        # from angle_min_rad by angle_increment_rad, range_max_m where nothing returned.
        laser = robot.get("laser")
        self.laser = None if laser is None else dict(laser, pose=(laser["pose"]["x_m"], laser["pose"]["y_m"], laser["pose"]["theta_rad"]))
        self._metres_per_tick = 2.0 * math.pi * self.wheel_radius_m / self.ticks_per_wheel_rev

    def increment(self, left_ticks, right_ticks):
        """Eq 1.1 for tick increments: (delta_s_m, delta_theta_rad)."""
        left = self.left_wheel_scale * self._metres_per_tick * left_ticks
        right = self.right_wheel_scale * self._metres_per_tick * right_ticks
        return 0.5 * (left + right), (right - left) / self.wheel_separation_m


class Hello:
    """What driftlab says first: the estimator's name, seed, params, robot, map (segments and a ray caster)
    and start pose, and its random stream."""

    def __init__(self, message):
        self.name = message["estimator"]
        self.seed = message["seed"]
        self.params = Params(message["params"])
        self.robot = Robot(message["robot"])
        start = message["start"]
        self.start = (start["x_m"], start["y_m"], start["theta_rad"])
        world_map = message.get("map")
        # Each wall edge as (x0, y0, x1, y1) in the map frame; empty without a world.
        self.segments = [tuple(s) for s in world_map["segments"]] if world_map else []
        self.map = MapCaster(self.segments)

    def random_stream(self, suffix=""):
        """The estimator's own stream, "estimator/<name>[/<suffix>]" under the run's seed (a plugin's
        context.random_stream(suffix)): same seed, same draws; another estimator's draws never shift it."""
        return RandomStream(self.seed, "estimator/" + self.name + ("/" + suffix if suffix else ""))


class Estimator:
    """Override what the estimator uses; the defaults ignore readings and report the start pose."""

    def __init__(self, hello):
        self.hello = hello

    def on_encoder(self, t_s, left_ticks, right_ticks):
        """Cumulative encoder counts at t_s (forward positive)."""

    def on_odometry(self, t_s, delta_s_m, delta_theta_rad, alpha_rad, added=None):
        """In place of encoder readings: one motion as a log's odometry reported it.

        added: None, or an IncrementVariance when the motion carries a
        covariance of its own (a bridged gap's), to add to the motion noise.
        An override that leaves out the `added` parameter is never passed one
        (what it misses is said once on stderr).

        By default, for an estimator that overrides on_encoder and not this,
        the motion becomes the cumulative counts that give it back through
        Robot.increment (Eq 1.1 inverted: each wheel's distance over its metres
        a tick; the fractions carried, so the counts never drift by half a
        tick), and on_encoder is called with them: an encoder-only estimator
        follows a replayed log's increments instead of standing still. Wheel
        counts hold no sideways motion: an increment whose alpha_rad (the
        move's direction off the heading) is not 0 is said once on stderr. An
        estimator that uses neither ignores it.
        """
        if type(self).on_encoder is Estimator.on_encoder:
            return
        robot = self.hello.robot
        state = self.__dict__.setdefault("_odometry_as_ticks", {"left": 0.0, "right": 0.0, "said": False})
        half_track = 0.5 * robot.wheel_separation_m * delta_theta_rad
        state["left"] += (delta_s_m - half_track) / (robot.left_wheel_scale * robot._metres_per_tick)
        state["right"] += (delta_s_m + half_track) / (robot.right_wheel_scale * robot._metres_per_tick)
        if not state["said"] and abs(alpha_rad) > 1e-6:
            state["said"] = True
            print("driftlab_estimator: on_odometry is not overridden; increments become encoder counts for on_encoder, "
                  "which leave out their alpha_rad (%g at t = %g s)" % (alpha_rad, t_s), file=sys.stderr)
        if added is not None and not state.get("said_added"):
            state["said_added"] = True
            print("driftlab_estimator: on_odometry is not overridden; increments become encoder counts for on_encoder, "
                  "which leave out a bridged gap's variance (at t = %g s)" % t_s, file=sys.stderr)
        self.on_encoder(t_s, int(round(state["left"])), int(round(state["right"])))

    def on_sonar(self, t_s, transducer, range_m, max_range):
        """A sonar reading; transducer indexes hello.robot.sonars; max_range: no echo."""

    def on_laser_scan(self, t_s, ranges_m):
        """A laser scan: one range a beam, as hello.robot.laser lays them out."""

    def estimate(self):
        """(x, y, theta), or ((x, y, theta), covariance): called at every record instant."""
        return self.hello.start


def _write(stream, message):
    stream.write(json.dumps(message, separators=(",", ":")) + "\n")
    stream.flush()


def _numbers(value):
    """A pose or a covariance as a flat list of floats, whatever holds it:
    lists, tuples, NumPy arrays (a 3 x 3 or 9), NumPy scalars."""
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [number for item in value for number in _numbers(item)]
    return [float(value)]


def _answer(seq, result):
    if hasattr(result, "tolist"):
        result = result.tolist()
    if len(result) == 2 and not isinstance(result[0], (int, float)):
        pose, covariance = result
    else:
        pose, covariance = result, None
    message = {"type": "estimate", "seq": seq, "pose": _numbers(pose)}
    if covariance is not None:
        message["covariance"] = _numbers(covariance)
    return message


def _odometry_caller(estimator):
    """call(t_s, delta_s_m, delta_theta_rad, alpha_rad, added): the estimator's on_odometry, given `added`
    (an IncrementVariance or None) only when it takes that parameter; else said once on stderr."""
    method = estimator.on_odometry
    try:
        parameters = inspect.signature(method).parameters.values()
        takes = any(p.name == "added" or p.kind == p.VAR_KEYWORD for p in parameters)
    except (TypeError, ValueError):  # a builtin without a signature: the four numbers only
        takes = False
    if takes:
        def call(t_s, delta_s_m, delta_theta_rad, alpha_rad, added):
            if added is None:
                method(t_s, delta_s_m, delta_theta_rad, alpha_rad)
            else:
                method(t_s, delta_s_m, delta_theta_rad, alpha_rad, added=added)
        return call
    said = []

    def call_without(t_s, delta_s_m, delta_theta_rad, alpha_rad, added):
        if added is not None and not said:
            said.append(True)
            print("driftlab_estimator: %s.on_odometry takes no `added`: a bridged gap's variance (from t = %g s on) "
                  "is not passed to it" % (type(estimator).__name__, t_s), file=sys.stderr)
        method(t_s, delta_s_m, delta_theta_rad, alpha_rad)
    return call_without


def _increment_variance(message):
    """An odometry message's `added`, as an IncrementVariance, or None."""
    added = message.get("added")
    if added is None:
        return None
    return IncrementVariance(added["s_m2"], added["theta_rad2"], added["s_theta_m_rad"])


def serve(factory, stdin=None, stdout=None):
    """Answers driftlab until it says end: factory(hello) makes the estimator."""
    stdin = stdin or sys.stdin.buffer
    stdout = stdout or sys.stdout
    lines = iter(stdin)
    first = json.loads(next(lines))
    if first.get("type") != "hello" or first.get("protocol") != PROTOCOL:
        _write(stdout, {"type": "error", "message": f"expected a protocol {PROTOCOL} hello"})
        return 1
    try:
        hello = Hello(first)
        estimator = factory(hello)
        hello.params.finish()
    except ParamError as e:
        _write(stdout, {"type": "error", "param": e.param, "message": e.message})
        return 0
    _write(stdout, {"type": "ready", "protocol": PROTOCOL})
    loads = json.loads
    on_encoder, on_odometry, on_sonar = estimator.on_encoder, _odometry_caller(estimator), estimator.on_sonar
    for line in lines:
        m = loads(line)
        kind = m["type"]
        if kind == "encoder":
            on_encoder(m["t_s"], m["left_ticks"], m["right_ticks"])
        elif kind == "sonar":
            on_sonar(m["t_s"], m["transducer"], m["range_m"], m["max_range"])
        elif kind == "laser":
            estimator.on_laser_scan(m["t_s"], m["ranges_m"])
        elif kind == "odometry":
            on_odometry(m["t_s"], m["delta_s_m"], m["delta_theta_rad"], m["alpha_rad"], _increment_variance(m))
        elif kind == "estimate":
            _write(stdout, _answer(m["seq"], estimator.estimate()))
        elif kind == "end":
            return 0
    return 0


def import_estimator(module_name, class_name):
    """The class `class_name` of module `module_name` (imported as `import` would).

    A module that is not there, or has no such class, is a ParamError
    (driftlab reports it as bad input, exit 2); an error inside the module as
    it is imported is the module's own and propagates.
    """
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as e:
        if e.name is None or not (module_name == e.name or module_name.startswith(e.name + ".")):
            raise  # the module is there and one of its own imports is not
        raise ParamError("", f"module: cannot import {module_name!r} ({e}); it is looked for in the config's "
                             f"folder and on PYTHONPATH") from None
    factory = getattr(module, class_name, None)
    if not callable(factory):
        raise ParamError("", f"class: module {module_name!r} ({getattr(module, '__file__', '?')}) has no class "
                             f"{class_name!r}")
    return factory


def _main(argv):
    """`python3 -m driftlab_estimator [MODULE:CLASS]`."""
    if not argv:
        return serve(Estimator)
    module_name, _, class_name = argv[0].partition(":")
    if len(argv) > 1 or not module_name or not class_name:
        print("usage: python3 -m driftlab_estimator [MODULE:CLASS]", file=sys.stderr)
        return 2
    return serve(lambda hello: import_estimator(module_name, class_name)(hello))


if __name__ == "__main__":
    # Through the imported module, not __main__: the estimator's own
    # `import driftlab_estimator` then names the same classes (Hello, Estimator).
    import driftlab_estimator
    sys.exit(driftlab_estimator._main(sys.argv[1:]))
