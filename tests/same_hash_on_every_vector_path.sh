#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A laser run gives the same hash on every vector path (DRIFTLAB_SIMD caps
# the widest): global localization (samples everywhere, beams past the
# field), kidnap recovery and tracking. A cap that names no path is refused.
#   same_hash_on_every_vector_path.sh DRIFTLAB
set -euo pipefail
driftlab="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "same_hash_on_every_vector_path: $*" >&2; exit 1; }

hash_of() {  # PATH SCENARIO: the run's hash on that path
  DRIFTLAB_SIMD="$1" "$driftlab" run "$2" --set 'snapshots=[]' --out "$work/$2_$1" |
    sed -n 's/.*, hash \([0-9a-f]\{16\}\)$/\1/p'
}
for scenario in office_global_laser kidnapped_laser corridor_tracking_laser; do
  plain=$(hash_of scalar "$scenario")
  [ -n "$plain" ] || fail "$scenario on the plain loop printed no hash"
  for path in avx2 avx512; do
    vector=$(hash_of "$path" "$scenario")
    [ "$vector" = "$plain" ] || fail "$scenario: hash $vector on $path, $plain on the plain loop"
  done
  echo "$scenario: $plain on scalar, avx2 and avx512 (each as far as this processor has it)"
done

set +e
DRIFTLAB_SIMD=sse9 "$driftlab" run corridor_tracking_laser --out "$work/refused" 2>"$work/refused.err"
status=$?
set -e
[ "$status" -eq 2 ] || fail "DRIFTLAB_SIMD=sse9 ended $status, not 2"
grep -q "DRIFTLAB_SIMD='sse9': not a vector path (scalar, avx2 or avx512)" "$work/refused.err" ||
  fail "DRIFTLAB_SIMD=sse9 said: $(cat "$work/refused.err")"
[ ! -e "$work/refused" ] || fail "the refused run wrote its folder"
