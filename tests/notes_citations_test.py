#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Every section (§) and equation (Eq) of the notes that driftlab's code,
data and docs cite is explained in docs/model.md, so a citation always
resolves to a page in the repository.

usage: notes_citations_test.py SOURCE_DIR
"""
import os
import re
import sys

source = sys.argv[1]
SECTION = re.compile(r"§\s?(\d+(?:\.\d+)*)")
EQUATION = re.compile(r"\bEq\.?\s?(\d+[-.]\d+)")
# "Eq 3-4 to 3-7", "§1.4.3-1.4.5", "§5.1-5.2": ranges name their ends.
RANGE_END = re.compile(r"(?:§\s?\d+(?:\.\d+)*|Eq\.?\s?\d+[-.]\d+)\s?(?:-|to|–)\s?(\d+(?:[-.]\d+)+)")
FOLDERS = ["estimators", "sim", "tools", "tests", "scenarios", "worlds", "robots", "examples", "docs"]

model = open(os.path.join(source, "docs", "model.md")).read()
explained_sections = set(SECTION.findall(model))
explained_equations = {e.replace(".", "-") for e in EQUATION.findall(model)}
for end in RANGE_END.findall(model):
    (explained_equations if "-" in end and "." not in end else explained_sections).add(end)


def covered(section):
    # §1.4.6 is explained where §1.4.6 is; a deeper one (§5.4.1) where its
    # parent is explained section by section (§5.4).
    parts = section.split(".")
    return any(".".join(parts[:k]) in explained_sections for k in range(len(parts), 0, -1))


missing = []
for folder in FOLDERS:
    for root, dirs, files in os.walk(os.path.join(source, folder)):
        dirs[:] = [d for d in dirs if d not in ("corpus", "crashes", "build")]
        for name in files:
            if not name.endswith((".h", ".cpp", ".py", ".sh", ".yaml", ".urdf", ".md", ".txt", ".in")):
                continue
            path = os.path.join(root, name)
            text = open(path, encoding="utf-8", errors="replace").read()
            for section in SECTION.findall(text):
                if not covered(section):
                    missing.append("%s: §%s" % (os.path.relpath(path, source), section))
            for equation in EQUATION.findall(text):
                if equation.replace(".", "-") not in explained_equations:
                    missing.append("%s: Eq %s" % (os.path.relpath(path, source), equation))
if missing:
    sys.exit("cited but not explained in docs/model.md:\n  " + "\n  ".join(sorted(set(missing))))
print("every § and Eq cited is explained in docs/model.md (%d sections, %d equations there)" %
      (len(explained_sections), len(explained_equations)))
