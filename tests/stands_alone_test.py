#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The repository stands on its own: no file points outside it, every link of
the README and docs/ reaches a file (and heading) in it, and "seed" means a
random seed, never the notes.

usage: stands_alone_test.py SOURCE_DIR
"""
import os
import re
import sys

source = sys.argv[1]
OUTSIDE = re.compile(r"\.\./shared\b|DESIGN\.md")
NOTES_AS_SEED = re.compile(r"\b(the|The) seed's (?!run|hash|value|record|row|metric|outcome|final|NEES|result|own record)|"
                           r"\bseed notes\b|\bin the seed\b|\bof the seed\b(?! stream)|\bby the seed's\b")
SKIP_DIRS = {".git", "build", "build-asan", "build-fuzz", "corpus", "crashes", "runs", "sdk"}
found = []
for root, dirs, files in os.walk(source):
    dirs[:] = [d for d in dirs if d not in SKIP_DIRS and not d.startswith("build")]
    for name in files:
        if not name.endswith((".h", ".cpp", ".py", ".sh", ".yaml", ".urdf", ".md", ".txt", ".in", ".cff", ".cmake")) \
                and name not in ("CMakeLists.txt", "run"):
            continue
        path = os.path.join(root, name)
        if os.path.abspath(path) == os.path.abspath(__file__):
            continue
        for number, line in enumerate(open(path, encoding="utf-8", errors="replace"), 1):
            for pattern, what in ((OUTSIDE, "points outside the repository"), (NOTES_AS_SEED, "calls the notes 'the seed'")):
                if pattern.search(line):
                    found.append("%s:%d: %s: %s" % (os.path.relpath(path, source), number, what, line.strip()[:120]))


def headings(path):
    """GitHub's anchors of a Markdown file's headings."""
    anchors = set()
    for line in open(path, encoding="utf-8"):
        match = re.match(r"^#+\s+(.*)", line)
        if match:
            anchors.add(re.sub(r"[^\w\- ]", "", match.group(1).strip().lower()).replace(" ", "-"))
    return anchors


docs = os.path.join(source, "docs")
for page in ["README.md"] + [os.path.join("docs", f) for f in sorted(os.listdir(docs)) if f.endswith(".md")]:
    text = open(os.path.join(source, page), encoding="utf-8").read()
    for link in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", link):
            continue
        path, _, anchor = link.partition("#")
        target = os.path.normpath(os.path.join(source, os.path.dirname(page), path)) if path else os.path.join(source, page)
        if not os.path.exists(target):
            found.append("%s: the link %s reaches no file" % (page, link))
        elif anchor and target.endswith(".md") and anchor not in headings(target):
            found.append("%s: the link %s reaches no heading" % (page, link))
if found:
    sys.exit("\n".join(found))
print("no file points outside the repository or calls the notes 'the seed'; every docs link resolves")
