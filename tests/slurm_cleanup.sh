#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The suite's cleanup fixture for the Slurm tests: stops every cluster left
# under WORK_ROOT (by a test killed before its own cleanup ran), removes
# WORK_ROOT, and fails when any daemon of those clusters still runs.
#   bash tests/slurm_cleanup.sh SOURCE_DIR WORK_ROOT
set -uo pipefail

source_dir=$(cd "$1" && pwd)
root=$2
[ -d "$root" ] || { echo "no Slurm test folders to clean up"; exit 0; }
root=$(cd "$root" && pwd)
stopped=0 failed=0
for cluster in "$root"/*/cluster; do
  [ -d "$cluster" ] || continue
  [ -s "$cluster/pids" ] && stopped=$((stopped + $(wc -l < "$cluster/pids")))
  bash "$source_dir/tools/slurm/local_cluster.sh" stop "$cluster" || failed=1
done
# Nothing of theirs may run on: no process whose command line names a cluster folder.
if survivors=$(pgrep -af -- "$root/[^ ]*/cluster"); then
  echo "still running after the cleanup:" >&2
  echo "$survivors" >&2
  failed=1
fi
rm -rf "$root"
[ "$failed" -eq 0 ] || exit 1
echo "stopped $stopped daemons left by the Slurm tests; none of them runs"
