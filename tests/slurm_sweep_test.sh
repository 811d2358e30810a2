#!/usr/bin/env bash
# The Slurm path for real: a one-node cluster on this machine
# (tools/slurm/local_cluster.sh), a sweep submitted as a job array of 3
# shards and a dependent merge job (tools/slurm/submit.sh --wait), and the
# merged folder compared byte for byte with the same sweep run here unsharded.
# Exit 77 (ctest: skipped, with the reason printed) when not root or without
# Debian's slurm-wlm and munge.
#   bash tests/slurm_sweep_test.sh DRIFTLAB_BINARY SOURCE_DIR
set -euo pipefail

driftlab=$1
source_dir=$2
work=$(mktemp -d /tmp/driftlab-slurm-test.XXXXXX)
cleanup() {
  bash "$source_dir/tools/slurm/local_cluster.sh" stop "$work/cluster" || true
  rm -rf "$work"
}
trap cleanup EXIT

status=0
started=$(bash "$source_dir/tools/slurm/local_cluster.sh" start "$work/cluster") || status=$?
if [ "$status" -eq 77 ]; then exit 77; fi
if [ "$status" -ne 0 ]; then
  cat "$work/cluster/"*.log >&2 || true
  exit 1
fi
eval "$started"

scenario="$source_dir/scenarios/quickstart.yaml"
sweep_args=(--seeds 1..6 --set duration_s=20 --grid encoders.wheel_noise_m2_per_m=1e-6,4e-6)
cd "$work"
if ! DRIFTLAB="$driftlab" timeout 240 bash "$source_dir/tools/slurm/submit.sh" --shards 3 --cpus 1 --out "$work/slurm" \
    --wait "$scenario" "${sweep_args[@]}"; then
  echo "the Slurm sweep failed; its logs:" >&2
  tail -n 20 "$work/slurm/logs/"*.out >&2 || true
  exit 1
fi
"$driftlab" sweep "$scenario" "${sweep_args[@]}" -j 2 --out "$work/local" --junit "$work/local.xml" >/dev/null 2>&1
for file in sweep.json sweep.csv; do
  cmp "$work/local/$file" "$work/slurm/sweep/$file"
done
cmp "$work/local.xml" "$work/slurm/junit.xml"
for k in 1 2 3; do
  grep -q "\"shard\": \"$k/3\"" "$work/slurm/shards/$k/sweep.json"
done
echo "slurm sweep: 3 array tasks and a merge job; the merged folder equals the unsharded sweep byte for byte"
