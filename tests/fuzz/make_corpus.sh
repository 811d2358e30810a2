#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Writes the starting corpora in tests/fuzz/corpus/ from the repository's own
# files (over the old seeds; inputs merged in from fuzz runs stay): every scenario, world and robot, a replay config, and the first lines
# of each log that `driftlab run --record` writes (ticks, truth, sonar), turned
# into the other formats replay reads (increments, velocities, TUM).
#   bash tests/fuzz/make_corpus.sh BUILD_DIR   (BUILD_DIR/tools/driftlab must exist)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
driftlab="${1:?usage: make_corpus.sh BUILD_DIR}/tools/driftlab"
corpus="$here/tests/fuzz/corpus"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

mkdir -p "$corpus"/{fuzz_scenario,fuzz_world,fuzz_robot,fuzz_odometry_log,fuzz_truth_log,fuzz_sonar_log}
cp "$here"/scenarios/*.yaml "$corpus/fuzz_scenario/"
cp "$here"/worlds/*.yaml "$corpus/fuzz_world/"
# A map_server map's YAML names its image beside it: the fuzz input's image is worlds/'s.
sed 's|^image: .*|image: "worlds/office_map.png"|' "$here/worlds/office_map.yaml" > "$corpus/fuzz_world/office_map.yaml"
mkdir -p "$corpus/fuzz_map_image"
cp "$here/worlds/office_map.png" "$corpus/fuzz_map_image/"
printf 'P2\n# a comment\n3 2\n255\n0 254 205\n254 254 0\n' > "$corpus/fuzz_map_image/plain.pgm"
printf 'P5 2 2 65535\n\0\0\xfe\xfe\xcd\xcd\0\0' > "$corpus/fuzz_map_image/wide.pgm"
printf 'P3\n2 1\n255\n0 0 0 254 254 254\n' > "$corpus/fuzz_map_image/colour.ppm"
cp "$here"/robots/*.urdf "$corpus/fuzz_robot/"

"$driftlab" run "$here/scenarios/office_global.yaml" --set duration_s=2 --record --out "$work/run" >/dev/null || true  # a 2 s run misses the thresholds; only its log is wanted
# The fuzz input sits in scenarios/, beside robots/ and worlds/.
sed -e 's|^robot: .*|robot: ../robots/pioneer3dx.urdf|' -e 's|^world: .*|world: ../worlds/office.yaml|' \
  "$work/run/replay.yaml" > "$corpus/fuzz_scenario/replay.yaml"

head -n 41 "$work/run/log/encoders.txt" > "$corpus/fuzz_odometry_log/ticks.csv"
# Increments (t dx dy dθ in the base frame) and velocities (t v ω), from the ticks.
python3 - "$work/run/log/encoders.txt" "$corpus/fuzz_odometry_log" <<'PY'
import sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l[0] != '#'][:41]
metres_per_tick, axle = 3.14159265358979 * 0.195 / 76600, 0.334
with open(sys.argv[2] + '/increments.csv', 'w') as inc, open(sys.argv[2] + '/velocities.csv', 'w') as vel:
    inc.write('t_s dx_m dy_m dtheta_rad\n'); vel.write('t_s v_m_s omega_rad_s\n')
    for (t0, l0, r0), (t1, l1, r1) in zip(rows, rows[1:]):
        dl, dr = (l1 - l0) * metres_per_tick, (r1 - r0) * metres_per_tick
        inc.write(f'{t1:.3f} {(dl + dr) / 2:.9g} 0 {(dr - dl) / axle:.9g}\n')
        vel.write(f'{t1:.3f} {(dl + dr) / 2 / (t1 - t0):.9g} {(dr - dl) / axle / (t1 - t0):.9g}\n')
PY
head -n 41 "$work/run/log/truth.txt" > "$corpus/fuzz_truth_log/plain.csv"
head -n 41 "$work/run/truth.tum" > "$corpus/fuzz_truth_log/truth.tum"
head -n 41 "$work/run/log/sonar.txt" > "$corpus/fuzz_sonar_log/sonar.txt"
mkdir -p "$corpus/fuzz_laser_log"
"$driftlab" run "$here/scenarios/office_global_laser.yaml" --set duration_s=1 --record --out "$work/laser_run" >/dev/null || true
head -n 6 "$work/laser_run/log/laser.txt" > "$corpus/fuzz_laser_log/laser.txt"
# Ranges only (no kinds), one scan.
{ printf '0.5'; for b in $(seq 181); do printf ' 2.5'; done; printf '\n'; } > "$corpus/fuzz_laser_log/short.txt"
# Hand-made edge cases: comments, commas, a header, a gap, a repeat, a late stamp.
printf '# ticks with a header, commas, a repeat, a late stamp and a gap\nt_s,left,right\n0,0,0\n0.01,5,6\n0.01,5,6\n0.005,3,3\n5.0,900,950\n' \
  > "$corpus/fuzz_odometry_log/messy.csv"
printf 't_s transducer range_m\n0 0 0.5\n0.04 15 5.0\n0.08 3 1.25 0\n0.12 4 2.5 0 3\n' > "$corpus/fuzz_sonar_log/short.csv"
mkdir -p "$corpus"/{fuzz_calibration_pairs,fuzz_square_stops,fuzz_sweep_folder,fuzz_run_metrics}
cp "$work/run/metrics.json" "$corpus/fuzz_run_metrics/office_global.json"
printf '# encoder measured (m): five 2 m runs\n2.000 1.987\n2.000 1.991\n2.001 1.985  # a comment\n\n1.999 1.990\n2.000 1.988\n' \
  > "$corpus/fuzz_calibration_pairs/range.txt"
printf '# encoder measured (rad)\n6.2832 6.301\n6.2832 6.297\n-6.2832 -6.30\n' > "$corpus/fuzz_calibration_pairs/turn.txt"
printf '# direction x_m y_m: where each 4 m square run stopped\ncw 0.012 -0.031\ncw 0.015 -0.028\nccw -0.020 0.011  # a comment\n\nccw -0.018 0.014\n' \
  > "$corpus/fuzz_square_stops/stops.txt"
# A sweep folder is its sweep.json, a line "---", then its sweep.csv.
(cd "$here" && "$driftlab" sweep scenarios/quickstart.yaml --seeds 1..2 --set duration_s=5 --grid estimators.samples.count=100,200 \
  -j 2 --out "$work/sw" >/dev/null 2>&1 && "$driftlab" sweep scenarios/quickstart.yaml --seeds 1..3 --set duration_s=5 --shard 2/3 \
  -j 1 --out "$work/sw2" >/dev/null 2>&1)
for d in sw sw2; do
  { cat "$work/$d/sweep.json"; printf '\n---\n'; cat "$work/$d/sweep.csv"; } > "$corpus/fuzz_sweep_folder/$d.txt"
done
echo "starting corpora written to $corpus"
