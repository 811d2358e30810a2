#!/usr/bin/env bash
# The merge after a sweep's job array (tools/slurm/submit.sh makes it depend on
# every array task): $DRIFTLAB_OUT/shards/* into $DRIFTLAB_OUT/sweep, exactly
# what the unsharded sweep writes, with JUnit XML beside it; with
# DRIFTLAB_CHECK=1 the job fails when an expect_sweep bound is missed.
#SBATCH --job-name=driftlab-merge
#SBATCH --cpus-per-task=1
set -euo pipefail

check=()
[ "${DRIFTLAB_CHECK:-0}" = 1 ] && check=(--check)
exec "$DRIFTLAB" merge "$DRIFTLAB_OUT"/shards/*[0-9] --out "$DRIFTLAB_OUT/sweep" --junit "$DRIFTLAB_OUT/junit.xml" "${check[@]}"
