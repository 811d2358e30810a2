#!/usr/bin/env bash
# The suite's last word on the processes its tests started (a ctest cleanup
# fixture every test binary requires): none of this build's programs may
# still run once the tests are done (a sweep's worker, a run a test started
# and lost). A process gets 5 s to finish exiting (LeakSanitizer's tracer,
# a clone of the test binary, can outlast its test by a moment); any still
# there then is listed, then killed, and this fails.
#   bash tests/no_process_outlives.sh BUILD_DIR
set -uo pipefail

build=$(cd "$1" && pwd)
leftovers() {
  local proc pid exe
  for proc in /proc/[0-9]*; do
    pid=${proc#/proc/}
    [ "$pid" = "$$" ] && continue
    exe=$(readlink "$proc/exe" 2>/dev/null) || continue  # gone, or a zombie: nothing runs
    case "$exe" in
      "$build"/*) echo "$pid $(tr '\0' ' ' < "$proc/cmdline" 2>/dev/null)" ;;
    esac
  done
}
found=$(leftovers)
for _ in $(seq 10); do
  [ -n "$found" ] || break
  sleep 0.5
  found=$(leftovers)
done
if [ -n "$found" ]; then
  echo "still running 5 s after the tests, started from $build:" >&2
  sed 's/^/  /' <<<"$found" >&2
  while read -r pid _; do kill -9 "$pid" 2>/dev/null || true; done <<<"$found"
  exit 1
fi
echo "no program of $build outlives the tests"
