#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fails when the program loads Bullet, OSMesa or GL: the replay path must run without them.
set -euo pipefail
program="$1"
libraries=$(ldd "$program")
if grep -iE 'libBullet|libOSMesa|libGL' <<<"$libraries"; then
  echo "$program loads the simulator's libraries (above)"
  exit 1
fi
echo "$program loads neither Bullet nor OSMesa ($(wc -l <<<"$libraries") libraries)"
