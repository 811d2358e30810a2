# SPDX-License-Identifier: Apache-2.0
"""Pipe-protocol clients that go wrong in one way each, for external_estimators_test.

Usage: misbehaving_client.py MODE [FILE]. Modes:
  exit_at_hello    exits with status 3 before answering
  hang             answers the hello, then never answers an estimate
  malformed        answers an estimate with a line that is not JSON
  out_of_order     answers an estimate with the wrong seq
  nan              answers a NaN pose (as Python's json writes it)
  refuse_param     refuses params.gate, as driftlab_estimator.ParamError does
  record FILE      answers the start pose and writes every line it got to FILE
  pid FILE         writes its pid to FILE, answers the hello, then hangs
  stderr           writes to stderr, then behaves
  slow_start       sleeps 2.5 s before it reads the hello (a slow import), then behaves
  traceback        raises 18 calls deep in its estimate (a traceback of many lines)
  setsid_child FILE  starts a child in its own session (setsid) that sleeps
                   for 10 minutes, writes that child's pid to FILE, then behaves
"""
import json
import os
import sys
import time

import driftlab_estimator as dl

mode = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else None
if mode == "exit_at_hello":
    sys.stdin.readline()
    print("giving up on purpose", file=sys.stderr)
    sys.exit(3)
if mode == "refuse_param":
    class Refuses(dl.Estimator):
        def __init__(self, hello):
            super().__init__(hello)
            hello.params.number("gate", 3.0, 0.0, 1.0)
    sys.exit(dl.serve(Refuses))
if mode == "slow_start":
    time.sleep(2.5)
if mode == "traceback":
    def deeper(level):
        if level == 0:
            raise ValueError("the filter diverged on purpose")
        return deeper(level - 1)

    class Breaks(dl.Estimator):
        def estimate(self):
            return deeper(18)
    sys.exit(dl.serve(Breaks))
if mode == "stderr":
    print("hello from stderr", file=sys.stderr, flush=True)
    sys.exit(dl.serve(dl.Estimator))

if mode == "setsid_child":
    import subprocess
    child = subprocess.Popen(["sleep", "600"], start_new_session=True)
    with open(out, "w") as f:
        f.write(str(child.pid))

record = open(out, "w") if mode == "record" else None
if mode == "pid":
    with open(out, "w") as f:
        f.write(str(os.getpid()))
for line in sys.stdin:
    if record:
        record.write(line)
    m = json.loads(line)
    if m["type"] == "hello":
        print(json.dumps({"type": "ready", "protocol": 1}), flush=True)
        if mode == "pid":
            time.sleep(600)
    elif m["type"] == "estimate":
        if mode == "hang":
            time.sleep(600)
        elif mode == "malformed":
            print("{this is not json", flush=True)
        elif mode == "out_of_order":
            print(json.dumps({"type": "estimate", "seq": m["seq"] + 1, "pose": [0, 0, 0]}), flush=True)
        elif mode == "nan":
            print(json.dumps({"type": "estimate", "seq": m["seq"], "pose": [float("nan"), 0, 0]}), flush=True)
        else:
            print(json.dumps({"type": "estimate", "seq": m["seq"], "pose": [0, 0, 0]}), flush=True)
    elif m["type"] == "end":
        break
if record:
    record.close()
