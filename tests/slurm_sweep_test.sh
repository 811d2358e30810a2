#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Slurm path for real: a one-node cluster on this machine
# (tools/slurm/local_cluster.sh), a sweep submitted as a job array of 3
# shards and a dependent merge job (tools/slurm/submit.sh --wait), and the
# merged folder compared byte for byte with the same sweep run here unsharded.
# Exit 77 (ctest: skipped) with one line naming what the machine lacks to host
# the cluster. The cluster lives in WORK_DIR/cluster: this script stops it on
# any exit it sees, and the suite's cleanup fixture (slurm_cleanup.sh) on one
# it does not (a SIGKILL from ctest's timeout).
#   bash tests/slurm_sweep_test.sh DRIFTLAB_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail

driftlab=$(realpath "$1")
source_dir=$(cd "$2" && pwd)
work=$(realpath -m "$3")
cluster="$source_dir/tools/slurm/local_cluster.sh"
cleanup() {
  bash "$cluster" stop "$work/cluster" || true
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP

bash "$cluster" stop "$work/cluster" 2>/dev/null || true  # a cluster an earlier, killed run left
rm -rf "$work"
mkdir -p "$work"
status=0
started=$(bash "$cluster" start "$work/cluster") || status=$?
if [ "$status" -eq 77 ]; then exit 77; fi
if [ "$status" -ne 0 ]; then
  echo "the one-node cluster did not start (above)" >&2
  exit 1
fi
eval "$started"

scenario="$source_dir/scenarios/quickstart.yaml"
sweep_args=(--seeds 1..6 --set duration_s=20 --grid encoders.wheel_noise_m2_per_m=1e-6,4e-6)
cd "$work"
# Well under ctest's 300 s: the jobs take about 15 s on a 2-core machine.
status=0
DRIFTLAB="$driftlab" timeout 150 bash "$source_dir/tools/slurm/submit.sh" --shards 3 --cpus 1 --out "$work/slurm" \
  --wait "$scenario" "${sweep_args[@]}" || status=$?
if [ "$status" -ne 0 ]; then
  if [ "$status" -eq 124 ]; then
    echo "the Slurm sweep's jobs did not finish within 150 s; the queue:" >&2
    timeout 5 squeue >&2 || true
  else
    echo "the Slurm sweep failed (exit $status); its jobs' logs:" >&2
  fi
  tail -n 20 "$work/slurm/logs/"*.out >&2 || true
  echo "the last lines of slurmctld.log and slurmd.log:" >&2
  tail -n 10 "$work/cluster/slurmctld.log" "$work/cluster/slurmd.log" >&2 || true
  exit 1
fi
"$driftlab" sweep "$scenario" "${sweep_args[@]}" -j 2 --out "$work/local" --junit "$work/local.xml" >/dev/null 2>&1
for file in sweep.json sweep.csv; do
  cmp "$work/local/$file" "$work/slurm/sweep/$file"
done
# The JUnit files agree but for the wall times, which a merge does not have.
cmp <(sed -E 's/ time="[0-9.]+"//g' "$work/local.xml") <(sed -E 's/ time="[0-9.]+"//g' "$work/slurm/junit.xml")
for k in 1 2 3; do
  grep -q "\"shard\": \"$k/3\"" "$work/slurm/shards/$k/sweep.json"
done
echo "slurm sweep: 3 array tasks and a merge job; the merged folder equals the unsharded sweep byte for byte"
