#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The steps of a CI job that gates an estimator on driftlab, as one script:
# the GitHub Actions workflow and the GitLab CI file beside it run these
# steps, and driftlab's own test suite runs them against the packages it
# builds, so what you copy is what is tested. Copy it into your repository
# (ci/driftlab_gate.sh, say).
#   driftlab_gate.sh packages DRIFTLAB_SOURCE DEBS_DIR
#       the three Debian packages into DEBS_DIR, built from a driftlab source
#       tree without its tests (a few minutes on two cores), unless DEBS_DIR
#       holds them already: keep DEBS_DIR in your CI's cache
#   driftlab_gate.sh install DEBS_DIR
#       install them with apt-get, which brings their dependencies (through
#       sudo when not root)
#   driftlab_gate.sh plugin SOURCE_DIR BUILD_DIR
#       build your estimator plugin (a CMake project that calls
#       find_package(driftlab)) against the installed libdriftlab-dev
#   driftlab_gate.sh gate SCENARIO [SWEEP ARGUMENTS...]
#       `driftlab sweep SCENARIO --check --junit` with your arguments (--seeds
#       1..20, --set ..., -j N): exit 0 when every bound held, 1 when one was
#       missed or a run failed, 2 on bad input; the JUnit XML is written
#       whatever the outcome, for the CI to show
# Settings: DRIFTLAB_JUNIT (default driftlab-junit.xml), DRIFTLAB_OUT (the
# sweep folder, default driftlab-sweep). DRIFTLAB_ROOT=DIR unpacks the
# packages into DIR with dpkg -x instead of installing them (no root, no
# apt; their dependencies must be there already) and runs DIR's driftlab.
set -euo pipefail

usage() {
  sed -n '2,25p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
fail() {
  echo "driftlab_gate.sh: $*" >&2
  exit 2
}
as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}
root="${DRIFTLAB_ROOT:-}"
[ -z "$root" ] || root="$(realpath -m "$root")"
driftlab="${root:+$root/usr/bin/}driftlab"
packages=(driftlab libdriftlab-dev python3-driftlab)

# The one .deb of each package in DIR, or nothing when one is missing.
debs_in() {
  local dir="$1" name found=()
  for name in "${packages[@]}"; do
    local matches=("$dir/${name}_"*.deb)
    [ -f "${matches[0]}" ] || return 1
    [ "${#matches[@]}" -eq 1 ] || fail "$dir holds ${#matches[@]} versions of $name; keep one"
    found+=("$(realpath "${matches[0]}")")
  done
  printf '%s\n' "${found[@]}"
}

case "${1:-}" in
  packages)
    [ $# -eq 3 ] || usage
    source_dir="$2" debs="$3"
    if debs_in "$debs" >/dev/null; then
      echo "driftlab_gate.sh: the packages are in $debs already:" $(cd "$debs" && ls ./*.deb)
      exit 0
    fi
    [ -f "$source_dir/tools/dev.sh" ] || fail "$source_dir is not a driftlab source tree (no tools/dev.sh)"
    DRIFTLAB_LINTIAN=0 bash "$source_dir/tools/dev.sh" package
    mkdir -p "$debs"
    cp "$source_dir"/build-package/packages/*.deb "$debs/"
    ;;
  install)
    [ $# -eq 2 ] || usage
    mapfile -t files < <(debs_in "$2") || true
    [ "${#files[@]}" -eq 3 ] || fail "$2 lacks one of ${packages[*]} (.deb); build them with: driftlab_gate.sh packages"
    if [ -n "$root" ]; then
      for file in "${files[@]}"; do dpkg -x "$file" "$root"; done
    else
      as_root apt-get update -qq
      DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${files[@]}" >/dev/null
    fi
    "$driftlab" --version
    ;;
  plugin)
    [ $# -eq 3 ] || usage
    cmake -S "$2" -B "$3" -DCMAKE_BUILD_TYPE=Release ${root:+-DCMAKE_PREFIX_PATH="$root/usr"} >/dev/null
    cmake --build "$3" -j "$(nproc)"
    ;;
  gate)
    [ $# -ge 2 ] || usage
    scenario="$2"
    shift 2
    status=0
    "$driftlab" sweep "$scenario" "$@" --check --junit "${DRIFTLAB_JUNIT:-driftlab-junit.xml}" \
      --out "${DRIFTLAB_OUT:-driftlab-sweep}" || status=$?
    case "$status" in
      0) echo "driftlab_gate.sh: every bound held" ;;
      1) echo "driftlab_gate.sh: a bound was missed or a run failed (see ${DRIFTLAB_JUNIT:-driftlab-junit.xml})" >&2 ;;
      *) echo "driftlab_gate.sh: driftlab exited $status: bad input or usage" >&2 ;;
    esac
    exit "$status"
    ;;
  *)
    usage
    ;;
esac
