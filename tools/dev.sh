#!/usr/bin/env bash
# driftlab's set-up, build and run in one place; the README's Quick start and
# CI (.ci/run) call it.
#   bash tools/dev.sh quickstart   install, build, run scenarios/quickstart.yaml
#   bash tools/dev.sh test         install, build, run the whole test suite, then the
#                                  suite again under ASan and UBSan (build-asan/)
#   bash tools/dev.sh test-release the Release suite only (the quicker half of `test`)
#   bash tools/dev.sh build        install and build only
#   bash tools/dev.sh readme-images  regenerate the README's pictures in tools/readme/
# Installs Debian 12 packages with apt-get (through sudo when not root) only
# when one is missing. Builds into ./build (Release).
set -euo pipefail

extra_packages=()
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

packages=(
  build-essential cmake pkg-config
  libbullet-dev libeigen3-dev liburdfdom-dev libtinyxml-dev libconsole-bridge-dev
  libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core
  libyaml-cpp-dev libgtest-dev libcli11-dev python3-matplotlib
)
# The test suite also starts a one-node Slurm cluster (tests/slurm_sweep_test.sh).
test_packages=(slurm-wlm munge)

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

# The suite under AddressSanitizer and UndefinedBehaviorSanitizer (a Debug
# build; any report fails its test), less the two 20-seed localization tests,
# which take a quarter of an hour there and run in the Release suite.
sanitized_tests() {
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DDRIFTLAB_SANITIZE=ON >/dev/null
  cmake --build build-asan -j "$(nproc)"
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E 'OfficeGlobal.FindsTheRobot|Kidnapped.RecoversIn'
}

case "${1:-}" in
  quickstart)
    build driftlab
    exec ./build/tools/driftlab run scenarios/quickstart.yaml
    ;;
  test)
    extra_packages=("${test_packages[@]}")
    build
    ctest --test-dir build --output-on-failure -j "$(nproc)"
    sanitized_tests
    ;;
  test-release)
    extra_packages=("${test_packages[@]}")
    build
    exec ctest --test-dir build --output-on-failure -j "$(nproc)"
    ;;
  build)
    build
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
  *)
    echo "usage: bash tools/dev.sh quickstart|test|test-release|build|readme-images" >&2
    exit 2
    ;;
esac
