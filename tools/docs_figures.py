#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Keeps the figures the docs quote equal to what driftlab computes.

    python3 tools/docs_figures.py DRIFTLAB --check   exit 1 naming every stale figure
    python3 tools/docs_figures.py DRIFTLAB --write   rewrite them in place
    (bash tools/dev.sh docs does the second)

A quoted figure is marked in the Markdown as <!--fig:NAME-->3.05<!--/fig-->;
docs/figures.yaml says, for each NAME, the driftlab command that computes it
(run with --json), the value's path in its summary, and the format. Every
command is deterministic (a seeded run or sweep), so the check cannot flake:
a figure differs only when what driftlab computes has changed. Wall-time
figures are not here: docs/benchmarks.md states the machine each came from.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import yaml

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARK = re.compile(r"<!--fig:([a-z0-9_]+)-->(.*?)<!--/fig-->")
PAGES = ["README.md"] + [os.path.join("docs", f) for f in sorted(os.listdir(os.path.join(HERE, "docs"))) if f.endswith(".md")]


def value_at(summary, path):
    node = summary
    for part in path.split("."):
        node = node[int(part)] if isinstance(node, list) else node[part]
    return node


def compute(driftlab, figures):
    values, summaries = {}, {}
    with tempfile.TemporaryDirectory() as work:
        for name, figure in figures.items():
            command = tuple(figure["command"])
            if command not in summaries:
                out = os.path.join(work, str(len(summaries)))
                done = subprocess.run([driftlab, *command, "--json", "--out", out], cwd=HERE, capture_output=True,
                                      text=True)
                summary = json.loads(done.stdout)
                if summary["exit_code"] == 2:
                    sys.exit("docs_figures: %s: driftlab %s: %s" % (name, " ".join(command), summary["error"]))
                summaries[command] = summary
            values[name] = figure.get("format", "%s") % value_at(summaries[command], figure["value"])
    return values


def main(argv):
    if len(argv) != 3 or argv[2] not in ("--check", "--write"):
        print(__doc__, file=sys.stderr)
        return 2
    driftlab, mode = os.path.abspath(argv[1]), argv[2]
    with open(os.path.join(HERE, "docs", "figures.yaml")) as f:
        figures = yaml.safe_load(f)
    values = compute(driftlab, figures)
    stale, used = [], set()
    for page in PAGES:
        path = os.path.join(HERE, page)
        text = open(path).read()

        def replace(match):
            name, quoted = match.group(1), match.group(2)
            used.add(name)
            if name not in values:
                stale.append("%s: figure %s is not in docs/figures.yaml" % (page, name))
                return match.group(0)
            if quoted != values[name]:
                stale.append("%s: %s is quoted as %s, driftlab now gives %s" % (page, name, quoted, values[name]))
            return "<!--fig:%s-->%s<!--/fig-->" % (name, values[name])

        new = MARK.sub(replace, text)
        if mode == "--write" and new != text:
            with open(path + ".partial", "w") as f:
                f.write(new)
            os.replace(path + ".partial", path)
    unused = sorted(set(figures) - used)
    for name in unused:
        stale.append("docs/figures.yaml: %s is quoted nowhere" % name)
    if mode == "--write":
        for line in stale:
            if "driftlab now gives" in line:
                print("updated " + line)
        return 0 if not unused else 1
    if stale:
        print("\n".join(stale) + "\n(bash tools/dev.sh docs rewrites them)", file=sys.stderr)
        return 1
    print("%d figures in the docs match what driftlab computes" % len(values))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
