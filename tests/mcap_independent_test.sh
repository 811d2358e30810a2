#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# driftlab's MCAP writer checked by Foxglove's own readers: a run written as
# run.mcap, read by tests/mcap_independent_check.mjs (@mcap/core's indexed
# and stream readers, every CRC, and each ros2msg channel's messages decoded
# with @foxglove/rosmsg2-serialization from the file's own schemas).
# The packages come from the npm registry (tools/dev.sh installs them into
# BUILD/npm); without Node or them the test is skipped (exit 77), saying why.
# Usage: mcap_independent_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir="$1" build_dir="$2"
npm_dir="$build_dir/npm"
# The sanitized build shares the Release build's packages (tools/dev.sh installs them once).
[ -d "$npm_dir/node_modules" ] || npm_dir="$source_dir/build/npm"
if ! command -v node >/dev/null; then
  echo "mcap_independent_test: skipped: no node on PATH (Debian's nodejs)"
  exit 77
fi
for package in @mcap/core fzstd @foxglove/rosmsg @foxglove/rosmsg2-serialization; do
  if [ ! -d "$npm_dir/node_modules/$package" ]; then
    echo "mcap_independent_test: skipped: $package is not installed in $npm_dir (tools/dev.sh test installs it from npm)"
    exit 77
  fi
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$build_dir/tools/driftlab" -q run "$source_dir/scenarios/quickstart.yaml" --set duration_s=20 --set sonar.enabled=true \
  --bag "$work/run.mcap" --out "$work/run" || [ $? -eq 1 ]
# ES modules resolve their imports beside the script: it runs from the packages' folder.
cp "$source_dir/tests/mcap_independent_check.mjs" "$npm_dir/"
node "$npm_dir/mcap_independent_check.mjs" "$work/run.mcap" > "$work/check.txt"
cut -c1-200 "$work/check.txt"
fail() { echo "mcap_independent_test: $*"; exit 1; }
counts="$(head -1 "$work/check.txt")"
for expected in "/joint_states=2001" "/truth=2001" "/clock=201" "/estimate/gaussian=201" "/map=1" "/tf_static=1" "/driftlab/scenario=1"; do
  [[ " $counts " == *" $expected "* ]] || fail "expected $expected in: $counts"
done
sonar="$(sed -n 's/.* \/sonar=\([0-9]*\).*/\1/p' <<< "$counts")"
kinds="$(sed -n 's/.*\/driftlab\/sonar_kind=\([0-9]*\).*/\1/p' <<< "$counts")"
[ -n "$sonar" ] && [ "$sonar" -gt 0 ] && [ "$sonar" = "$kinds" ] || fail "sonar readings $sonar and kinds $kinds"
grep -q '^FIRST /truth {"header":{"stamp":{"sec":0,"nanosec":0},"frame_id":"map"},"pose":{"position":{"x":0' "$work/check.txt" ||
  fail "the first /truth message decodes otherwise"
grep -q '^FIRST /map {"header":{"stamp":{"sec":0,"nanosec":0},"frame_id":"map"},"info":{"map_load_time":{"sec":0,"nanosec":0},"resolution":0.05' \
  "$work/check.txt" || fail "the /map grid decodes otherwise"
grep -q '^FIRST /sonar {"header":{"stamp":.*"variance":0}' "$work/check.txt" || fail "no /sonar message decoded, with its variance"
# Latched as map_server and static_transform_publisher offer them; the rest reliable and volatile.
for expected in "/map durability=1" "/tf_static durability=1" "/driftlab/scenario durability=1" "/tf durability=2" "/joint_states durability=2"; do
  grep -q "^QOS $expected reliability=1$" "$work/check.txt" || fail "expected QOS $expected reliability=1 in: $(grep '^QOS' "$work/check.txt" | tr '\n' ' ')"
done
echo "mcap_independent_test: Foxglove's readers take driftlab's MCAP: $(wc -l < "$work/check.txt") lines"
