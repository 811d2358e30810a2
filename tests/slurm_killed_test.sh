#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A test's shell killed with SIGKILL while its cluster runs, as ctest's
# timeout kills a test: it starts the one-node cluster in WORK_DIR/cluster from
# a shell that then kills itself. The daemons outlive it; the suite's cleanup
# fixture (slurm_cleanup.sh, which runs after this) must stop every one.
# Exit 77 when the machine cannot host the cluster.
#   bash tests/slurm_killed_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail

source_dir=$(cd "$1" && pwd)
work=$(realpath -m "$2")
cluster="$source_dir/tools/slurm/local_cluster.sh"
bash "$cluster" stop "$work/cluster" 2>/dev/null || true
rm -rf "$work"
mkdir -p "$work"
status=0
bash "$cluster" check >/dev/null || status=$?
if [ "$status" -eq 77 ]; then bash "$cluster" check; exit 77; fi

status=0
bash -c 'bash "$1" start "$2" >/dev/null && kill -9 $$' _ "$cluster" "$work/cluster" || status=$?
if [ "$status" -ne 137 ]; then
  echo "the shell that started the cluster ended with $status, not by SIGKILL (137)" >&2
  exit 1
fi
alive=0
while read -r pid; do kill -0 "$pid" 2>/dev/null && alive=$((alive + 1)); done < "$work/cluster/pids"
if [ "$alive" -ne 3 ]; then
  echo "expected munged, slurmctld and slurmd to outlive the killed shell; $alive of them run" >&2
  exit 1
fi
echo "a killed shell left its cluster's 3 daemons running, for the cleanup fixture to stop"
