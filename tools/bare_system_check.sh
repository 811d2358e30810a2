#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian packages on a bare Debian 12: `bash tools/dev.sh bare-check`
# builds them, makes a minimal root file system with debootstrap (minbase:
# apt and nothing else), and runs this script inside it (chroot), where it
# installs the three packages with apt-get as the CI kit and the Dockerfile
# do (examples/ci/driftlab_gate.sh install), then from an empty folder runs
# a shipped scenario by name, a user's scenario with a Python estimator over
# the pipe (the module imported with no PYTHONPATH), and builds and runs the
# plugin template of libdriftlab-dev with Debian's compiler.
#   bare_system_check.sh FOLDER   (inside the root: FOLDER holds the .debs and driftlab_gate.sh)
set -euo pipefail
folder="$1"
fail() { echo "bare_system_check: $*" >&2; exit 1; }
export DEBIAN_FRONTEND=noninteractive LC_ALL=C.UTF-8
unset PYTHONPATH DRIFTLAB_PATH

echo "== apt-get install the three packages"
bash "$folder/driftlab_gate.sh" install "$folder"
[ "$(command -v driftlab)" = /usr/bin/driftlab ] || fail "driftlab is not /usr/bin/driftlab"
man -w driftlab >/dev/null 2>&1 || [ -f /usr/share/man/man1/driftlab.1.gz ] || fail "no manual page"

mkdir -p /tmp/user && cd /tmp/user
echo "== a shipped scenario by name"
driftlab run office_global --out /tmp/user/office_global

echo "== a user's scenario with a Python estimator over the pipe"
python3 -c 'import driftlab_estimator, sys; sys.stdout.write(driftlab_estimator.__file__ + "\n")' |
  grep -qx /usr/lib/python3/dist-packages/driftlab_estimator.py || fail "python3 does not import driftlab_estimator from the package"
cp /usr/share/driftlab/examples/python_ekf/* .
driftlab run corridor_python_ekf.yaml --out /tmp/user/python_ekf

echo "== the plugin template, built against libdriftlab-dev"
apt-get install -y -qq --no-install-recommends cmake g++ make >/dev/null
cp -r /usr/share/doc/libdriftlab-dev/examples/gaussian_plugin /tmp/user/plugin
cd /tmp/user/plugin
cmake -S . -B build >/dev/null
cmake --build build >/dev/null
driftlab run gaussian_plugin.yaml --out /tmp/user/plugin_run
echo "the packages install and work on a bare Debian 12"
