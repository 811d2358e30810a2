# SPDX-License-Identifier: Apache-2.0
"""`driftlab bench`'s figures for the Python module (python3 -m driftlab._bench REPEATS): one JSON line.

in_process_readings_per_second: readings a second into a do-nothing Python
estimator in-process (an estimate after every tenth), the workload of the
bench's pipe figure; run_call_s and run_own_s: driftlab.run("quickstart")
as called from Python, whole, against the run's own time inside it (what
`driftlab run` reports as its time), medians of REPEATS.
"""
import json
import statistics
import sys
import time

import driftlab
from driftlab import _driftlab


class _DoNothing(driftlab.Estimator):
    def on_encoder(self, t_s, left_ticks, right_ticks):
        pass


def main(repeats):
    scenario = driftlab.load_scenario("quickstart")
    rates, calls, owns = [], [], []
    for _ in range(repeats):
        rates.append(_driftlab.bench_readings_per_second(scenario._loaded, _DoNothing, 1_000_000))
        start = time.perf_counter()
        result = driftlab.run(scenario)
        calls.append(time.perf_counter() - start)
        owns.append(result.wall_time_s)
    print(json.dumps({"in_process_readings_per_second": statistics.median(rates),
                      "run_call_s": statistics.median(calls), "run_own_s": statistics.median(owns),
                      "repeats": repeats}))


if __name__ == "__main__":
    main(max(1, min(int(sys.argv[1]) if len(sys.argv) > 1 else 3, 100)))
