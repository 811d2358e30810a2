#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The SDK as a user meets it: driftlab installed into a fresh prefix, the C++
# plugin example configured and built against that installed package alone
# (not this build tree), its scenario run and its sweep gate checked; then the
# Python example over the pipe protocol, twice to the same hash, and its gate.
# Usage: sdk_examples_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" source="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"

cmake --install "$build" --prefix "$prefix" >/dev/null
driftlab="$prefix/bin/driftlab"
# What a plugin must include is estimators/ alone: no simulator header is installed or included.
[ ! -e "$prefix/include/driftlab/sim" ] || { echo "the SDK installs sim/ headers"; exit 1; }
if grep -rlE '#include ["<](sim/|btBullet|BulletDynamics|LinearMath|GL/|yaml-cpp)' "$prefix/include"; then
  echo "installed headers above include the simulator's"; exit 1
fi

# Only the prefix: no package registry, no build tree on the search path.
cmake -S "$source/examples/ekf_plugin" -B "$work/ekf" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >/dev/null
found=$(grep '^driftlab_DIR:' "$work/ekf/CMakeCache.txt" | cut -d= -f2)
[ "$found" = "$prefix/lib/cmake/driftlab" ] || { echo "found driftlab at $found, not in $prefix"; exit 1; }
cmake --build "$work/ekf" >/dev/null
library="$work/ekf/libsonar_ekf.so"

echo "== the C++ plugin example"
"$driftlab" run "$source/examples/ekf_plugin/corridor_ekf.yaml" --set "estimators.ekf.library=$library" --out "$work/run"
"$driftlab" sweep "$source/examples/ekf_plugin/corridor_ekf.yaml" --set "estimators.ekf.library=$library" \
            -j 2 --check --junit "$work/ekf.xml" --out "$work/sweep" | grep -v '^sweep: '
grep -q '<testsuite' "$work/ekf.xml"

echo "== the Python example"
first=$("$driftlab" run "$source/examples/python_ekf/corridor_python_ekf.yaml" --out "$work/py1" | tee /dev/stderr | grep -o 'hash [0-9a-f]*')
second=$("$driftlab" run "$source/examples/python_ekf/corridor_python_ekf.yaml" --out "$work/py2" | grep -o 'hash [0-9a-f]*')
[ "$first" = "$second" ] || { echo "the Python example gave $first, then $second"; exit 1; }
grep -q 'sonar_ekf.py: done' "$work/py1/ekf.log"
"$driftlab" sweep "$source/examples/python_ekf/corridor_python_ekf.yaml" -j 2 --check --out "$work/pysweep" | grep -v '^sweep: '

echo "== the installed command line: plot from ../share/driftlab, bash completion"
[ -f "$prefix/share/bash-completion/completions/driftlab" ] || { echo "no bash completion installed"; exit 1; }
"$driftlab" plot "$work/run" >/dev/null
[ -f "$work/run/trajectories.png" ] || { echo "the installed driftlab did not plot"; exit 1; }
echo "== shipped data by name, from an empty folder, from the install and not the source tree"
mkdir -p "$work/empty"
(
  cd "$work/empty"
  listed=$("$driftlab" list robots)
  [ "$listed" = "pioneer3dx  $prefix/share/driftlab/robots/pioneer3dx.urdf" ] || { echo "list robots said: $listed"; exit 1; }
  "$driftlab" run quickstart --out "$work/by_name" | grep -q 'hash 7d805f2c963b8f41' || { echo "quickstart by name"; exit 1; }
  grep -q "^name: quickstart" "$work/by_name/scenario.yaml"
  printf 'name: mine\nworld: room\nrobot: pioneer3dx\nduration_s: 2\ncommands:\n  - {at: 0.5, move: 0.5}\nestimators:\n  dead_reckoning: {}\n' > mine.yaml
  "$driftlab" run mine.yaml --out "$work/mine" >/dev/null
  if "$driftlab" run quikstart --out "$work/none" 2>"$work/none.err"; then echo "a misspelt name ran"; exit 1; fi
  grep -q "did you mean 'quickstart'" "$work/none.err" || { cat "$work/none.err"; exit 1; }
)
echo "the SDK examples build against the installed package and meet their thresholds"
