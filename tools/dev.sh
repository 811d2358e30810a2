#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# driftlab's set-up, build and run in one place; the README's Quick start and
# CI (.ci/run) call it.
#   bash tools/dev.sh quickstart   install, build, run scenarios/quickstart.yaml
#   bash tools/dev.sh test         install, build, run the whole test suite, then the
#                                  suite again under ASan and UBSan (build-asan/)
#   bash tools/dev.sh test-release the Release suite only (the quicker half of `test`)
#   bash tools/dev.sh test-quick   the tests labelled quick (ctest -L quick), under a minute
#   bash tools/dev.sh build        install and build only
#   bash tools/dev.sh package      the Debian packages (driftlab, libdriftlab-dev, python3-driftlab)
#                                  from a build without tests (build-package/), checked by lintian
#   bash tools/dev.sh bare-check   those packages installed with apt into a bare Debian 12
#                                  (debootstrap minbase, build-package/bare-root) and run there
#   bash tools/dev.sh readme-images  regenerate the README's pictures in tools/readme/
#   bash tools/dev.sh docs         recompute the figures the docs quote (docs/figures.yaml)
#   bash tools/dev.sh fuzz [SECONDS] [TARGET...]
#                                  build the libFuzzer targets with clang (build-fuzz/)
#                                  and run each for SECONDS (default 600), nproc at a time
# Installs Debian 12 packages with apt-get (through sudo when not root) only
# when one is missing. Builds into ./build (Release).
set -euo pipefail

extra_packages=()
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

packages=(
  build-essential cmake pkg-config lld
  libbullet-dev libeigen3-dev liburdfdom-dev libtinyxml-dev libconsole-bridge-dev
  libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core
  libyaml-cpp-dev libgtest-dev libcli11-dev nlohmann-json3-dev libboost-math-dev python3-matplotlib
  # The Python module (tools/python/): pybind11 against Debian's python3, with NumPy.
  pybind11-dev python3-dev python3-numpy
  # ROS bags: ROS 1 through rosbag_storage and the message headers, ROS 2 through SQLite and Fast CDR.
  librosbag-storage-dev libstd-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libsensor-msgs-dev libtf2-msgs-dev
  libros-rosgraph-msgs-dev libvisualization-msgs-dev libsqlite3-dev libfastcdr-dev
  # MCAP: zstd and lz4 chunks, zlib's CRC-32.
  libzstd-dev liblz4-dev zlib1g-dev
)
# The test suite also starts a one-node Slurm cluster (tests/slurm_sweep_test.sh), validates
# JSON outputs, checks the trajectory alignment against NumPy, reads driftlab's bags with ROS's own Python reader,
# and runs the Python module's tests with pytest.
test_packages=(slurm-wlm munge python3-jsonschema python3-yaml python3-numpy python3-pytest
               python3-rosbag python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-sensor-msgs python3-tf2-msgs
               nodejs)
# Debian's npm, unless an npm is there already (a Node.js of another source brings its own).
command -v npm >/dev/null || test_packages+=(npm)
# Foxglove's MCAP readers, from the npm registry, pinned: the check of driftlab's MCAP
# writer (tests/mcap_independent_test.sh) is skipped, saying why, where they cannot be fetched.
npm_packages=(@mcap/core@2.2.2 fzstd@0.1.1 @foxglove/rosmsg@5.0.5 @foxglove/rosmsg2-serialization@3.1.0)

install_npm_packages() {
  local dir=build/npm
  [ -f "$dir/.installed" ] && [ "$(cat "$dir/.installed")" = "${npm_packages[*]}" ] && return 0
  command -v npm >/dev/null || return 0
  mkdir -p "$dir"
  if (cd "$dir" && timeout 300 npm install --silent --no-audit --no-fund --no-save "${npm_packages[@]}" >/dev/null 2>&1); then
    echo "${npm_packages[*]}" > "$dir/.installed"
  else
    echo "driftlab: could not fetch ${npm_packages[*]} from npm; the MCAP cross-check will be skipped" >&2
  fi
}

# install_packages [EXTRA...]: the packages above and these.
install_packages() {
  local missing=()
  for p in "${packages[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "driftlab: installing ${missing[*]}" >&2
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# build [TARGET]: configure and build everything, or one target.
build() {
  install_packages ${extra_packages[@]+"${extra_packages[@]}"}
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j "$(nproc)" ${1:+--target "$1"}
}

# ctest shows no reason for a skipped test; the Slurm tests say theirs in their output.
skip_reasons() {
  grep -h 'cannot host a cluster:' "$1/Testing/Temporary/LastTest.log" 2>/dev/null | sort -u |
    sed 's/^local_cluster.sh: /driftlab: the Slurm tests were skipped: this machine /' || true
  grep -h '^mcap_independent_test: skipped:' "$1/Testing/Temporary/LastTest.log" 2>/dev/null | sort -u |
    sed 's/^mcap_independent_test: skipped: /driftlab: the MCAP cross-check was skipped: /' || true
}

# The suite under AddressSanitizer and UndefinedBehaviorSanitizer (a Debug
# build, its libraries at -O1; any report fails its test), less the tests
# labelled `long` (tests/test_labels.cmake.in): the 20-seed localization
# tests, the 10,000-sample shipped scenarios' run and replay, the long
# statistical tests (many seeds or long runs of code that shorter tests run
# under the sanitizers too), the check of the docs' figures and the SDK
# examples (a plugin built against an instrumented install would need the
# sanitizers' flags of its own). All of them run in the Release suite; with
# them `.ci/run` would pass its 25 minutes on 2 cores.
sanitized_tests() {
  # DRIFTLAB_SANITIZE builds the libraries at -O1 and the tests at -O0 (CMakeLists.txt).
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DDRIFTLAB_SANITIZE=ON >/dev/null
  cmake --build build-asan -j "$(nproc)"
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -LE long
  skip_reasons build-asan
}

# The Debian packages (cmake/debian_packages.cmake) from a build of the
# command line alone, into build-package/packages beside the CI kit's
# script (the Dockerfile's build context); lintian fails them on any error
# or warning (DRIFTLAB_LINTIAN=0 skips it, as the CI kit does).
package() {
  install_packages
  cmake -S . -B build-package -DCMAKE_BUILD_TYPE=Release -DDRIFTLAB_BUILD_TESTS=OFF >/dev/null
  cmake --build build-package -j "$(nproc)"
  rm -rf build-package/packages
  (cd build-package && cpack -G DEB >/dev/null)
  rm -rf build-package/packages/_CPack_Packages
  cp examples/ci/driftlab_gate.sh build-package/packages/
  if [ "${DRIFTLAB_LINTIAN:-1}" = 1 ]; then
    install_packages lintian
    lintian --fail-on error,warning build-package/packages/*.deb
  fi
  ls -l build-package/packages
}

# tools/bare_system_check.sh inside a fresh debootstrap root of Debian 12
# (minbase), made from the mirror apt uses here; needs root (chroot, mount).
bare_check() {
  package
  install_packages debootstrap
  local root="$here/build-package/bare-root" mirror
  mirror=$(grep -hoE '^(URIs:|deb) *https?://[^ ]*debian/?( |$)' /etc/apt/sources.list /etc/apt/sources.list.d/*.sources 2>/dev/null |
           grep -oE 'https?://[^ ]*' | head -n 1 || true)
  mirror=${mirror:-http://deb.debian.org/debian}
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" umount "$root/dev/pts" "$root/proc" 2>/dev/null || true
  "${sudo[@]}" rm -rf --one-file-system "$root"
  "${sudo[@]}" debootstrap --variant=minbase bookworm "$root" "$mirror" >/dev/null
  "${sudo[@]}" mkdir -p "$root/tmp/driftlab"
  "${sudo[@]}" cp build-package/packages/* tools/bare_system_check.sh "$root/tmp/driftlab/"
  "${sudo[@]}" cp /etc/resolv.conf "$root/etc/resolv.conf"
  "${sudo[@]}" mount -t proc proc "$root/proc"
  "${sudo[@]}" mount --bind /dev/pts "$root/dev/pts"
  local status=0
  "${sudo[@]}" chroot "$root" /bin/bash /tmp/driftlab/bare_system_check.sh /tmp/driftlab || status=$?
  "${sudo[@]}" umount "$root/dev/pts" "$root/proc"
  # A root that failed is kept to look into (the next run replaces it); one that passed is 1 GB of nothing.
  [ "$status" -ne 0 ] || "${sudo[@]}" rm -rf --one-file-system "$root"
  return "$status"
}

# fuzz SECONDS TARGET...: each target from its kept corpus (tests/fuzz/corpus/)
# into a working corpus in build-fuzz/; a crash, leak, hang (10 s) or sanitizer
# report leaves its input in build-fuzz/crashes/TARGET/ and fails the command.
fuzz() {
  local seconds="$1"
  shift
  install_packages clang
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRIFTLAB_FUZZ=ON >/dev/null
  cmake --build build-fuzz -j "$(nproc)" --target "$@"
  local failed=0 running=0 target
  for target in "$@"; do
    mkdir -p "build-fuzz/corpus/$target" "build-fuzz/crashes/$target"
    cp -n "tests/fuzz/corpus/$target"/* "build-fuzz/corpus/$target/"
    LSAN_OPTIONS="suppressions=$here/tests/lsan.supp" \
      "build-fuzz/tests/fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="build-fuzz/crashes/$target/" "build-fuzz/corpus/$target" \
      >"build-fuzz/$target.log" 2>&1 &
    running=$((running + 1))
    if [ "$running" -ge "$(nproc)" ]; then wait -n || failed=1; running=$((running - 1)); fi
  done
  while [ "$running" -gt 0 ]; do wait -n || failed=1; running=$((running - 1)); done
  for target in "$@"; do
    local runs done_line
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "build-fuzz/$target.log" | tail -n 1 | grep -o '[0-9]*$' || echo '?')
    # libFuzzer ends a clean run with "Done N runs in S second(s)"; a failure stops it early.
    done_line=$(grep -o '^Done [0-9]* runs in [0-9]* second' "build-fuzz/$target.log" | tail -n 1 || true)
    echo "$target: $runs executions, ${done_line:+${done_line#Done * runs in }s, }$(ls "build-fuzz/corpus/$target" | wc -l) corpus inputs," \
      "$(ls "build-fuzz/crashes/$target" | wc -l) failing inputs$([ -n "$done_line" ] || echo " (stopped early)")" "(log: build-fuzz/$target.log)"
  done
  return "$failed"
}

case "${1:-}" in
  quickstart)
    build driftlab
    exec ./build/tools/driftlab run scenarios/quickstart.yaml
    ;;
  test)
    extra_packages=("${test_packages[@]}")
    build
    install_npm_packages
    ctest --test-dir build --output-on-failure -j "$(nproc)"
    skip_reasons build
    sanitized_tests
    ;;
  test-quick)
    # The labelled quick subset (under a minute on 2 cores): ctest -L quick.
    extra_packages=("${test_packages[@]}")
    build
    ctest --test-dir build --output-on-failure -j "$(nproc)" -L quick
    ;;
  test-release)
    extra_packages=("${test_packages[@]}")
    build
    install_npm_packages
    ctest --test-dir build --output-on-failure -j "$(nproc)"
    skip_reasons build
    ;;
  build)
    build
    ;;
  package)
    package
    ;;
  bare-check)
    bare_check
    ;;
  docs)
    # Rewrites the figures the docs quote (docs/figures.yaml) from what driftlab computes now.
    build driftlab
    python3 tools/docs_figures.py build/tools/driftlab --write
    ;;
  readme-images)
    # The README's two pictures: office_global mid-convergence, and its errors.
    build driftlab
    out=$(mktemp -d)
    ./build/tools/driftlab render scenarios/office_global.yaml --at 2.5 --size 1024x800 --out tools/readme/office_global_t2.5.png
    ./build/tools/driftlab run scenarios/office_global.yaml --out "$out/run" >/dev/null
    ./build/tools/driftlab plot "$out/run" >/dev/null
    cp "$out/run/errors.png" tools/readme/office_global_errors.png
    rm -rf "$out"
    ls -l tools/readme
    ;;
  fuzz)
    seconds="${2:-600}"
    shift $(($# < 2 ? $# : 2))
    targets=("$@")
    [ ${#targets[@]} -gt 0 ] || targets=(fuzz_scenario fuzz_world fuzz_robot fuzz_odometry_log fuzz_truth_log fuzz_sonar_log
                                         fuzz_calibration_pairs fuzz_square_stops fuzz_sweep_folder fuzz_run_metrics
                                         fuzz_scenario_overrides fuzz_command_line)
    fuzz "$seconds" "${targets[@]}"
    ;;
  *)
    echo "usage: bash tools/dev.sh quickstart|test|test-quick|test-release|build|package|bare-check|docs|readme-images|fuzz" >&2
    exit 2
    ;;
esac
