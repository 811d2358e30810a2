#!/usr/bin/env bash
# The suite's last word on the processes its tests started (a ctest cleanup
# fixture every test binary requires): none of this build's programs may
# still run once the tests are done (a sweep's worker, a run a test started
# and lost). Any that does is listed, then killed, and this fails.
#   bash tests/no_process_outlives.sh BUILD_DIR
set -uo pipefail

build=$(cd "$1" && pwd)
leftovers=()
for proc in /proc/[0-9]*; do
  pid=${proc#/proc/}
  [ "$pid" = "$$" ] && continue
  exe=$(readlink "$proc/exe" 2>/dev/null) || continue  # gone, or a zombie: nothing runs
  case "$exe" in
    "$build"/*) leftovers+=("$pid $(tr '\0' ' ' < "$proc/cmdline" 2>/dev/null)") ;;
  esac
done
if [ ${#leftovers[@]} -gt 0 ]; then
  echo "still running after the tests, started from $build:" >&2
  printf '  %s\n' "${leftovers[@]}" >&2
  for entry in "${leftovers[@]}"; do kill -9 "${entry%% *}" 2>/dev/null || true; done
  exit 1
fi
echo "no program of $build outlives the tests"
