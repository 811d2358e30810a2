#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# driftlab links no OSMesa (nor, through it, LLVM): a command or run that
# draws nothing never loads it, and the first snapshot does.
#   loads_osmesa_on_first_use.sh DRIFTLAB
set -euo pipefail
driftlab="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "loads_osmesa_on_first_use: $*" >&2; exit 1; }

if ldd "$driftlab" | grep -iE 'libOSMesa|libLLVM'; then fail "$driftlab links OSMesa (above)"; fi
# The dynamic loader names every library it opens, at the start or by dlopen.
opened() { LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -oE 'file=[^ ]*libOSMesa[^ ]*' | sort -u || true; }
[ -z "$(opened "$driftlab" --version)" ] || fail "driftlab --version loaded OSMesa"
[ -z "$(opened "$driftlab" run quickstart --set duration_s=1 --set 'snapshots=[]' --out "$work/plain")" ] ||
  fail "a run without snapshots loaded OSMesa"
[ -f "$work/plain/metrics.json" ] || fail "the run without snapshots wrote no metrics.json"
[ -n "$(opened "$driftlab" run quickstart --set duration_s=1 --out "$work/drawn")" ] ||
  fail "a run with a snapshot did not load OSMesa"
ls "$work/drawn"/snapshot_*.png >/dev/null 2>&1 || fail "the run with a snapshot wrote no PNG"
echo "loads_osmesa_on_first_use: OSMesa is loaded by the first snapshot and by nothing else"
