#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The command line's conventions: --quiet prints nothing on stdout, --json
one parseable summary whatever the outcome, -j follows the CPU affinity, the
bash completion (generated from the command table) completes commands and
their options, and plot finds its script beside the executable and draws a
sweep folder.

usage: cli_conventions_test.py DRIFTLAB SOURCE_DIR WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys

driftlab, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
quickstart = os.path.join(source, "scenarios", "quickstart.yaml")
short = [quickstart, "--set", "duration_s=20"]
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


def run(args, **kwargs):
    return subprocess.run([driftlab, *args], cwd=work, capture_output=True, text=True, **kwargs)


# --quiet: nothing on stdout, the exit code unchanged.
quiet = run(["run", *short, "--out", "quiet", "--quiet"])
check(quiet.returncode == 0 and quiet.stdout == "", "--quiet printed %r (exit %d)" % (quiet.stdout, quiet.returncode))

# --json: one document, the metrics inside; and for bad input too.
done = run(["--json", "run", *short, "--out", "json"])
summary = json.loads(done.stdout)
check(summary["command"] == "run" and summary["exit_code"] == done.returncode == 0, "--json run: %s" % summary)
check(summary["metrics"]["trajectory_hash"] == json.load(open(os.path.join(work, "json", "metrics.json")))["trajectory_hash"],
      "--json's metrics are not the folder's")
bad = run(["run", os.path.join(work, "none.yaml"), "--json"])
summary = json.loads(bad.stdout)
check(bad.returncode == 2 and summary["exit_code"] == 2 and "none.yaml" in summary["error"] and summary["folder"] is None,
      "--json of a missing file: %s" % summary)
sweep = run(["sweep", *short, "--seeds", "1..2", "-j", "2", "--out", "sweep", "--json"])
summary = json.loads(sweep.stdout)
check(summary["sweep"]["runs"] == 2 and summary["folder"] == "sweep", "--json sweep: %s" % summary.get("folder"))

# -j defaults to the cores this process may run on.
if shutil.which("taskset"):
    pinned = subprocess.run(["taskset", "-c", "0", driftlab, "sweep", *short, "--seeds", "1..2", "--out", "pinned"],
                            cwd=work, capture_output=True, text=True)
    check(", 1 worker process(es)" in pinned.stdout, "under taskset -c 0: %s" % pinned.stdout.splitlines()[:1])

# The completion script, as bash would use it.
script = os.path.join(os.path.dirname(driftlab), "driftlab.bash")
check(os.path.isfile(script), "no driftlab.bash beside the executable")
generated = run(["completion", "bash"]).stdout
check(open(script).read() == generated, "driftlab.bash is not what `driftlab completion bash` prints")


def complete(*words):
    line = "source %s; COMP_WORDS=(%s); COMP_CWORD=%d; _driftlab; printf '%%s\\n' \"${COMPREPLY[@]}\"" % (
        script, " ".join("'%s'" % w for w in words), len(words) - 1)
    return subprocess.run(["bash", "-c", line], cwd=work, capture_output=True, text=True).stdout.split()


check(complete("driftlab", "swe") == ["sweep"], "driftlab swe<TAB>: %s" % complete("driftlab", "swe"))
check(complete("driftlab", "sweep", "x.yaml", "--gr") == ["--grid"], "driftlab sweep --gr<TAB>")
check("--record" in complete("driftlab", "run", "--"), "driftlab run --<TAB> lacks --record")
check("--json" in complete("driftlab", "run", "--j"), "driftlab run --j<TAB> lacks --json")

# plot: a run folder and a sweep folder, as SVG.
for folder, names in (("json", ("errors", "nees", "trajectories")), ("sweep", ("sweep_metrics", "sweep_rates"))):
    plotted = run(["plot", folder, "--format", "svg"])
    check(plotted.returncode == 0, "plot %s: %s" % (folder, plotted.stderr))
    for name in names:
        path = os.path.join(work, folder, name + ".svg")
        check(os.path.isfile(path) and open(path).read(200).lstrip().startswith("<?xml"), "no SVG %s" % path)

# A copy of the executable without the script beside it says where it looked.
os.makedirs(os.path.join(work, "bin"))
shutil.copy(driftlab, os.path.join(work, "bin", "driftlab"))
alone = subprocess.run([os.path.join(work, "bin", "driftlab"), "plot", "json"], cwd=work, capture_output=True, text=True)
check(alone.returncode == 2 and "plot_run.py is neither beside this executable nor in ../share/driftlab" in alone.stderr,
      "a lone copy: %s" % alone.stderr)
shutil.copy(os.path.join(os.path.dirname(driftlab), "plot_run.py"), os.path.join(work, "bin"))
beside = subprocess.run([os.path.join(work, "bin", "driftlab"), "plot", "json"], cwd=work, capture_output=True, text=True)
check(beside.returncode == 0, "a copy with the script beside it: %s" % beside.stderr)

if failures:
    sys.exit("\n".join(failures))
print("--quiet, --json, -j, completion and plot behave")
