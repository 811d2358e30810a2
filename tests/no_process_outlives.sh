#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The suite's last word on the processes its tests started (a ctest cleanup
# fixture every test binary requires): no program of this build may run on
# with no ctest above it (a sweep's worker, a run a test started and lost,
# reparented to init once its test ended). A process still under ctest is a
# test that is running, and is left alone. One that is orphaned gets 5 s to
# finish exiting (LeakSanitizer's tracer, a clone of the test binary, can
# outlast its test by a moment); any still there then is listed, then
# killed, and this fails.
#   bash tests/no_process_outlives.sh BUILD_DIR
set -uo pipefail

build=$(cd "$1" && pwd)

# under_ctest PID: some ancestor of PID is ctest.
under_ctest() {
  local pid=$1 exe
  while [ "$pid" -gt 1 ]; do
    exe=$(readlink "/proc/$pid/exe" 2>/dev/null) || return 1
    [ "${exe##*/}" = ctest ] && return 0
    pid=$(awk '/^PPid:/ {print $2}' "/proc/$pid/status" 2>/dev/null)
    [ -n "$pid" ] || return 1
  done
  return 1
}

orphans() {
  local proc pid exe
  for proc in /proc/[0-9]*; do
    pid=${proc#/proc/}
    [ "$pid" = "$$" ] && continue
    exe=$(readlink "$proc/exe" 2>/dev/null) || continue  # gone, or a zombie: nothing runs
    case "$exe" in
      "$build"/*) under_ctest "$pid" || echo "$pid $(tr '\0' ' ' < "$proc/cmdline" 2>/dev/null)" ;;
    esac
  done
}
found=$(orphans)
for _ in $(seq 10); do
  [ -n "$found" ] || break
  sleep 0.5
  found=$(orphans)
done
if [ -n "$found" ]; then
  echo "still running 5 s after their tests, started from $build:" >&2
  sed 's/^/  /' <<<"$found" >&2
  while read -r pid _; do kill -9 "$pid" 2>/dev/null || true; done <<<"$found"
  exit 1
fi
echo "no program of $build outlives its test"
