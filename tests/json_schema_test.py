#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""metrics.json and sweep.json as driftlab writes them validate against the
JSON Schemas published in docs/schema/, and the JUnit file carries its time
attributes, the version and a reproduce command with the sweep's settings.

usage: json_schema_test.py DRIFTLAB SOURCE_DIR WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

import jsonschema

driftlab, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


def schema(name):
    with open(os.path.join(source, "docs", "schema", name)) as f:
        document = json.load(f)
    jsonschema.Draft202012Validator.check_schema(document)
    return jsonschema.Draft202012Validator(document)


def run(*args, expect):
    done = subprocess.run([driftlab, *args], cwd=work, capture_output=True, text=True)
    if done.returncode != expect:
        sys.exit(f"driftlab {' '.join(args)}: exit {done.returncode}, expected {expect}\n{done.stderr}")
    return done.stdout


def load(path):
    with open(os.path.join(work, path)) as f:
        return json.load(f)


metrics_schema, sweep_schema = schema("metrics.schema.json"), schema("sweep.schema.json")

# office_goto has goals, quickstart expectations; soak's short version the memory check.
run("run", os.path.join(source, "scenarios", "office_goto.yaml"), "--out", "goto", expect=0)
run("run", os.path.join(source, "scenarios", "quickstart.yaml"), "--out", "quick", expect=0)
for folder in ("goto", "quick"):
    metrics = load(f"{folder}/metrics.json")
    metrics_schema.validate(metrics)
    assert metrics["schema_version"] == 1
    assert isinstance(metrics["passed"], bool)
assert load("goto/metrics.json")["goals"], "office_goto wrote no goals"
version = run("--version", expect=0).strip()
quick = load("quick/metrics.json")
assert version == f"driftlab {quick['driftlab_version']} (revision {quick['driftlab_revision']})", version

# A grid sweep in which one combination misses a run threshold: its JUnit
# testcases name the command that reproduces the run, grid value included.
scenario = os.path.join(source, "scenarios", "quickstart.yaml")
grid = "estimators.gaussian.error_model.k_range_m2_per_m=9.59228e-07,1e-12"
run("sweep", scenario, "--seeds", "1..2", "-j", "2", "--grid", grid, "--set", "duration_s=60",
    "--out", "sweep", "--junit", "sweep.xml", expect=0)
sweep = load("sweep/sweep.json")
sweep_schema.validate(sweep)
assert len(sweep["combinations"]) == 2

suites = ElementTree.parse(os.path.join(work, "sweep.xml")).getroot()
assert float(suites.get("time")) > 0, suites.attrib
properties = {p.get("name"): p.get("value") for p in suites.iter("property")}
assert properties["driftlab_revision"] == quick["driftlab_revision"], properties
cases = list(suites.iter("testcase"))
assert all(c.get("time") is not None for c in cases)
outputs = [c.findtext("system-out") for c in cases if c.findtext("system-out")]
assert outputs, "no run missed a threshold: the grid's second value no longer makes the Gaussian overconfident"
assert all("--set duration_s=60 --set estimators.gaussian.error_model.k_range_m2_per_m=1e-12" in o for o in outputs), outputs

# Both files refuse what the schema forbids, so the schema is not vacuous.
broken = dict(quick, passed="yes")
try:
    metrics_schema.validate(broken)
    sys.exit("the metrics schema accepted passed: \"yes\"")
except jsonschema.ValidationError:
    pass
print("metrics.json and sweep.json validate against docs/schema/; the JUnit file has times and reproduce commands")
