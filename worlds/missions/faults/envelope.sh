#!/bin/sh
# The fault envelope of the default mission (README "Faults"): for each fault of this folder,
# batches of RUNS runs (the default mission's variation: a new forest, start, goal and stick per
# run; the fault's start drawn in [2, 12] s) at each magnitude, printing the collisions and
# failures. Usage: worlds/missions/faults/envelope.sh [hoverguard] [runs] [lidar runs]
set -eu
HG=${1:-build/apps/hoverguard}
RUNS=${2:-20}
LIDAR_RUNS=${3:-5}
DIR=$(cd "$(dirname "$0")" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# measure FILE KEY RUNS VALUE...: the batch with `KEY: VALUE` at each value.
measure() {
  file=$1 key=$2 runs=$3
  shift 3
  for value in "$@"; do
    sed -e "s#\.\./\.\./forest\.yaml#$DIR/../../forest.yaml#" \
        -e "s#^\(    $key:\) [^\#]*#\1 $value   #" "$DIR/$file" > "$TMP/m.yaml"
    out="$TMP/out_${file%.yaml}_$value"
    "$HG" batch "$TMP/m.yaml" --runs "$runs" --jobs 1 --seed 1 --out "$out" > /dev/null
    python3 -c "import json,sys; s=json.load(open(sys.argv[1])); a=s['all'];
print('%-14s %-13s %-10s runs %3d  collisions %2d  failures %2d  goal %2d  min clearance %.2f m' % (
      sys.argv[2], sys.argv[3], sys.argv[4], a['runs'], a['collisions'], a['failures'],
      a['goal_reached'], a['min_clearance_m']['min'] if a['min_clearance_m']['min'] is not None else float('nan')))" "$out/summary.json" "${file%.yaml}" "$key" "$value"
  done
}
measure blackout.yaml duration_s "$RUNS" 1 2 4 8 16
measure frozen.yaml duration_s "$RUNS" 1 2 4 8 16
measure latency_spike.yaml latency_s "$RUNS" 0.25 0.5 1 2
measure gust.yaml wind_mps "$RUNS" "[0,-4,0]" "[0,-8,0]" "[0,-12,0]" "[0,-16,0]"
measure thrust_loss.yaml loss_percent "$RUNS" 10 20 30 40 50
measure dropout_burst.yaml rate_hz "$LIDAR_RUNS" 0.25 0.5 1 2
measure spurious.yaml probability "$LIDAR_RUNS" 0.0001 0.001 0.01
