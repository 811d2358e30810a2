#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The dependency rule of the layers, checked on every test run.

Each folder may include only the folders below it (LAYERS), only the
libraries its layer owns (EXTERNAL), and no file may reach itself through its
includes. Each layer's library links only the layers below it, and the session
and log layers link neither Bullet nor OSMesa (BUILD/layer_links.txt, written
at configure time). Usage: layer_dependencies.py SOURCE_DIR LAYER_LINKS_FILE
"""
import os
import re
import sys

# Folder -> the folders it may include, bottom up.
LAYERS = {
    "estimators": [],
    "sim/config": ["estimators"],
    "sim/model": ["estimators", "sim/config"],
    "sim/external": ["estimators", "sim/config"],
    "sim/estimator_types": ["estimators", "sim/config", "sim/model", "sim/external"],
    "sim/session": ["estimators", "sim/config", "sim/model", "sim/external", "sim/estimator_types"],
    "sim/logs": ["estimators", "sim/config", "sim/model", "sim/external", "sim/estimator_types", "sim/session"],
    "sim/physics": ["estimators", "sim/config", "sim/model"],
    "sim/render": ["estimators", "sim/config", "sim/model", "sim/external", "sim/estimator_types", "sim/session"],
    "sim/run": ["estimators", "sim/config", "sim/model", "sim/external", "sim/estimator_types", "sim/session", "sim/physics", "sim/render"],
    "sim/sweep": ["estimators", "sim/config", "sim/model", "sim/external", "sim/estimator_types", "sim/session", "sim/physics", "sim/render",
                  "sim/run"],
    "tools/plugins": ["estimators"],
    "tools": ["estimators", "sim/config", "sim/model", "sim/external", "sim/estimator_types", "sim/session", "sim/logs", "sim/physics",
              "sim/render", "sim/run", "sim/sweep"],
    # The Python module: the commands' library (tools) inside an interpreter.
    "tools/python": ["estimators", "sim/config", "sim/model", "sim/external", "sim/estimator_types", "sim/session", "sim/logs",
                     "sim/physics", "sim/render", "sim/run", "sim/sweep", "tools"],
}

# Angle-bracket includes beyond the C++ standard library (<name>), by prefix,
# and the layers that may use them: each library belongs to one layer (and
# to the interfaces it exposes upwards: yaml-cpp through config's reader,
# nlohmann/json through config's JSON text).
EXTERNAL = {
    "Eigen/": "estimators",
    "boost/math/": "estimators",
    # The compiler's vector intrinsics, for the estimators' runtime-dispatched
    # paths (simd_path.h), each behind an x86-64 guard.
    "immintrin.h": "estimators",
    "yaml-cpp/": "sim/config",
    "urdf_parser/": "sim/model",
    "tinyxml.h": "sim/model",
    "console_bridge/": "sim/model",
    "btBulletDynamicsCommon.h": "sim/physics",
    "BulletDynamics/": "sim/physics",
    "BulletCollision/": "sim/physics",
    "LinearMath/": "sim/physics",
    "GL/": "sim/render",
    "ft2build.h": "sim/render",
    "png.h": "sim/model",
    "nlohmann/": "sim/config",
    "CLI/": "tools",
    "pybind11/": "tools/python",
    "Python.h": "tools/python",
    # The sanitizers' own interface (a sanitized build's leak check before a
    # quick exit; a rosbag writer let go on purpose after a failed write).
    "sanitizer/": "sim/logs",
    # ROS bags: rosbag_storage and the ROS 1 message headers, SQLite and Fast CDR for ROS 2.
    "rosbag/": "sim/logs",
    "ros/": "sim/logs",
    "nav_msgs/": "sim/logs",
    "sensor_msgs/": "sim/logs",
    "geometry_msgs/": "sim/logs",
    "std_msgs/": "sim/logs",
    "tf2_msgs/": "sim/logs",
    "rosgraph_msgs/": "sim/logs",
    "visualization_msgs/": "sim/logs",
    "fastcdr/": "sim/logs",
    "sqlite3.h": "sim/logs",
    "bzlib.h": "sim/logs",
    # MCAP's chunk compression and CRC.
    "zstd.h": "sim/logs",
    "lz4frame.h": "sim/logs",
    "zlib.h": "sim/logs",
}
# POSIX headers: anywhere but estimators/, which must build on any platform Eigen does.
POSIX = ("unistd.h", "poll.h", "signal.h", "fcntl.h", "sys/", "sched.h", "dlfcn.h", "spawn.h")

# Libraries that the session and log layers must not link.
FORBIDDEN_LINKS = {"driftlab_external": ["PkgConfig::BULLET", "PkgConfig::OSMESA"],
                   "driftlab_estimator_types": ["PkgConfig::BULLET", "PkgConfig::OSMESA"],
                   "driftlab_session": ["PkgConfig::BULLET", "PkgConfig::OSMESA"],
                   "driftlab_logs": ["PkgConfig::BULLET", "PkgConfig::OSMESA"]}

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def layer_of(relative):
    folder = os.path.dirname(relative)
    return folder if folder in LAYERS else None


def may_use_external(layer, header):
    for prefix, owner in EXTERNAL.items():
        if header.startswith(prefix):
            return owner == layer or owner in LAYERS[layer]
    if header.startswith(POSIX):
        return layer != "estimators"
    return re.fullmatch(r"[a-z_]+", header) is not None  # the standard library


def main():
    source_dir, links_file = sys.argv[1], sys.argv[2]
    failures = []
    graph = {}
    files = 0
    for top in ("estimators", "sim", "tools"):
        for root, _, names in os.walk(os.path.join(source_dir, top)):
            for name in sorted(names):
                if not name.endswith((".h", ".cpp")):
                    continue
                relative = os.path.relpath(os.path.join(root, name), source_dir)
                layer = layer_of(relative)
                if layer is None:
                    failures.append(f"{relative}: not in a layer folder ({', '.join(LAYERS)})")
                    continue
                files += 1
                graph[relative] = []
                with open(os.path.join(source_dir, relative), encoding="utf-8") as source:
                    for number, line in enumerate(source, 1):
                        match = INCLUDE.match(line)
                        if not match:
                            continue
                        kind, header = match.groups()
                        where = f"{relative}:{number}"
                        if kind == "<":
                            if not may_use_external(layer, header):
                                failures.append(f"{where}: {layer} may not include <{header}>")
                            continue
                        target_layer = os.path.dirname(header)
                        if target_layer != layer and target_layer not in LAYERS[layer]:
                            failures.append(f"{where}: {layer} may not include \"{header}\" "
                                            f"({target_layer} is not below it)")
                        graph[relative].append(header)
    # Include cycles: a depth-first search over project headers.
    state = {}

    def visit(node, stack):
        state[node] = "open"
        stack.append(node)
        for child in graph.get(node, []):
            if state.get(child) == "open":
                failures.append("include cycle: " + " -> ".join(stack[stack.index(child):] + [child]))
            elif child not in state and child in graph:
                visit(child, stack)
        stack.pop()
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    # What each layer's library links, all the way down.
    order = {f"driftlab_{folder.split('/')[-1]}": folder for folder in LAYERS if folder.startswith("sim/")}
    order["driftlab_estimators"] = "estimators"
    with open(links_file, encoding="utf-8") as links:
        for line in links:
            target, _, closure = line.strip().partition(": ")
            linked = [item for item in closure.split(";") if item]
            for item in linked:
                if item in order and order[item] not in LAYERS[order[target]]:
                    failures.append(f"{target} links {item}, which is not below it")
                if item in FORBIDDEN_LINKS.get(target, []):
                    failures.append(f"{target} links {item}: a replay must run without it")
    if failures:
        print("layer dependencies broken:\n  " + "\n  ".join(failures))
        return 1
    print(f"layer dependencies hold: {files} files in {len(LAYERS)} layers, no include cycle, "
          "session and logs link neither Bullet nor OSMesa")
    return 0


if __name__ == "__main__":
    sys.exit(main())
