#!/usr/bin/env bash
# One shard of a driftlab sweep as one task of a Slurm job array: task K of
# an array 1-N runs `driftlab sweep SCENARIO ... --shard K/N` into
# $DRIFTLAB_OUT/shards/K. tools/slurm/submit.sh submits it (and the merge job
# after it); it reads, from the environment sbatch passes on:
#   DRIFTLAB           the driftlab binary, on a file system every node sees
#   DRIFTLAB_SCENARIO  the scenario file, the same path for every task
#   DRIFTLAB_ARGS      the sweep's other arguments (--seeds, --set, --grid), one a line
#   DRIFTLAB_OUT       the sweep's folder
# A task that is requeued (preempted, a node lost) resumes its shard: the
# runs it finished before are not made again.
#SBATCH --job-name=driftlab-sweep
#SBATCH --cpus-per-task=2
#SBATCH --requeue
set -euo pipefail

k=${SLURM_ARRAY_TASK_ID:?submit this as a job array (tools/slurm/submit.sh)}
n=${SLURM_ARRAY_TASK_COUNT:?}
args=()
if [ -n "${DRIFTLAB_ARGS:-}" ]; then mapfile -t args <<< "$DRIFTLAB_ARGS"; fi
out="$DRIFTLAB_OUT/shards/$k"
resume=()
[ -f "$out.partial/plan.json" ] && resume=(--resume)
exec "$DRIFTLAB" sweep "$DRIFTLAB_SCENARIO" "${args[@]}" --shard "$k/$n" -j "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$out" "${resume[@]}"
