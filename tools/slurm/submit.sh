#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Submits a driftlab sweep to Slurm: a job array of N shards
# (tools/slurm/sweep.sbatch), then a merge job that runs once every shard has
# succeeded (tools/slurm/merge.sbatch). Run it from a driftlab checkout or
# as installed (PREFIX/share/driftlab/slurm/), on a file system the compute
# nodes share.
#   bash tools/slurm/submit.sh --shards N --out DIR [--cpus C] [--check] [--wait]
#        [--sbatch 'OPTIONS'] SCENARIO [--seeds 1..200] [--set K=V]... [--grid K=V1,V2]...
# --cpus: worker processes per shard (default 2); --check: the merge job fails
# when an expect_sweep bound is missed; --wait: return when the merge job
# ends, with its exit code; --sbatch: further options for both jobs
# (--partition=..., --time=..., --account=...). DRIFTLAB names the binary
# (default: the installed driftlab these scripts came with, PREFIX/bin/driftlab
# for PREFIX/share/driftlab/slurm/, else build/tools/driftlab in a checkout,
# else driftlab on the PATH). The merged sweep is DIR/sweep, its JUnit
# XML DIR/junit.xml, each task's log under DIR/logs.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
usage() {
  sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
shards="" out="" cpus=2 check=0 wait=() extra_sbatch=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    --check) check=1; shift ;;
    --wait) wait=(--wait); shift ;;
    --sbatch) read -r -a extra_sbatch <<< "$2"; shift 2 ;;
    -h|--help) usage ;;
    -*) echo "submit.sh: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] && [ -n "$shards" ] && [ -n "$out" ] || usage
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards must be a whole number >= 1" >&2; exit 2; }

if [ -z "${DRIFTLAB:-}" ]; then
  for DRIFTLAB in "$here/../../../bin/driftlab" build/tools/driftlab "$(command -v driftlab || true)"; do
    [ -x "$DRIFTLAB" ] && break
  done
fi
[ -x "$DRIFTLAB" ] || { echo "submit.sh: no driftlab at '$DRIFTLAB' (install or build it, or set DRIFTLAB)" >&2; exit 2; }
export DRIFTLAB="$(realpath "$DRIFTLAB")"
export DRIFTLAB_SCENARIO="$1"
shift
DRIFTLAB_ARGS=$(printf '%s\n' "$@")
export DRIFTLAB_ARGS="${DRIFTLAB_ARGS%$'\n'}"
mkdir -p "$out/logs"
export DRIFTLAB_OUT="$(realpath "$out")"
export DRIFTLAB_CHECK=$check

array=$(sbatch --parsable --array="1-$shards" --cpus-per-task="$cpus" --output="$DRIFTLAB_OUT/logs/shard-%a.out" \
  "${extra_sbatch[@]}" "$here/sweep.sbatch")
array=${array%%;*}
echo "submit.sh: shards: job array $array (1-$shards)" >&2
echo "submit.sh: merge: after every shard succeeds, into $DRIFTLAB_OUT/sweep" >&2
sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --output="$DRIFTLAB_OUT/logs/merge.out" \
  "${wait[@]}" "${extra_sbatch[@]}" "$here/merge.sbatch"
