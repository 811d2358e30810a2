#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Every test of the build carries one of the suite's labels.

A GoogleTest case gets its label from its suite in tests/test_labels.cmake.in;
one whose suite is named nowhere there is `unlabelled`. Script tests get
theirs in tests/CMakeLists.txt. A test with none of the labels below would
run in no labelled subset, or (were quick the default) in the quick one
whatever it costs. Usage: every_test_labelled.py BUILD_DIR
"""
import json
import subprocess
import sys

LABELS = {"quick", "slow", "statistical", "scenario"}


def main():
    listing = subprocess.run(["ctest", "--test-dir", sys.argv[1], "--show-only=json-v1"], check=True,
                             capture_output=True, text=True).stdout
    tests = json.loads(listing)["tests"]
    missing = []
    for test in tests:
        labels = set()
        for prop in test.get("properties", []):
            if prop["name"] == "LABELS":
                labels = set(prop["value"])
        if not labels & LABELS:
            missing.append(f"{test['name']} ({', '.join(sorted(labels)) or 'no label'})")
    if missing:
        print(f"{len(missing)} of {len(tests)} tests have none of {sorted(LABELS)}; give their suite a label "
              "in tests/test_labels.cmake.in (or the test one in tests/CMakeLists.txt):\n  " + "\n  ".join(missing))
        return 1
    print(f"every one of {len(tests)} tests carries one of {sorted(LABELS)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
