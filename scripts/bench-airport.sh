#!/bin/bash
# The airport case study's year (fixtures/airport, the design variant from the tower at
# the study's resolution and step) by annual-glare, against the Radiance way: the
# reference gensky + oconv + rpict -ab 0 -ps 1 per step, timed on N steps spread over the
# year's daylight steps and scaled to all of them. Prints both wall times and the ratio.
# Usage: scripts/bench-airport.sh [N=20] [RES=128] [STEP=20]
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-20}; RES=${2:-128}; STEP=${3:-20}
eval "$(../shared/tools/radiance-ref)"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
cargo build --release -q -p annual-glare
AG=$PWD/target/release/annual-glare
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
VIEW="-vta -vp -150 5 41.6 -vd 1 0 -0.16 -vu 0 0 1 -vh 180 -vv 180"
SITE="-a 42.93 -o 71.44 -m 75"
cd fixtures/airport
SCENE="materials.rad pv_material.rad site.rad pv_array.rad"
# ours: the whole year
t0=$(date +%s.%N)
"$AG" $VIEW -x $RES -y $RES $SITE -step $STEP -ab 0 -out "$TMP/ours" $SCENE > "$TMP/ours.txt"
t1=$(date +%s.%N)
ours=$(echo "$t1 - $t0" | bc -l)
steps=$(awk -F'\t' '$1=="daylight_steps_run"{print $2}' "$TMP/ours.txt")
# the reference: N daylight steps spread over the year (every (steps/N)th daylight step)
awk -F, 'NR>1{print $1, $2, $3}' "$TMP/ours/design_steps.csv" > "$TMP/daylight.txt"
total=$(wc -l < "$TMP/daylight.txt")
stride=$(( total / N ))
t0=$(date +%s.%N)
for k in $(seq 0 $((N - 1))); do
  read -r mo da hr < <(sed -n "$((k * stride + 1))p" "$TMP/daylight.txt")
  "$R/gensky" $mo $da $hr $SITE +s > "$TMP/sky.rad"
  "$R/oconv" "$TMP/sky.rad" skyenv.rad $SCENE > "$TMP/s.oct"
  "$R/rpict" -ab 0 -ps 1 $VIEW -x $RES -y $RES "$TMP/s.oct" > "$TMP/s.hdr"
done
t1=$(date +%s.%N)
ref_n=$(echo "$t1 - $t0" | bc -l)
ref_year=$(echo "$ref_n / $N * $steps" | bc -l)
printf 'airport year, %s x %s, every %s min, %s daylight steps (design variant)\n' $RES $RES $STEP $steps
printf 'ours (annual-glare, whole year): %.1f s\n' $ours
printf 'reference gensky+oconv+rpict -ab 0 -ps 1: %.2f s for %d steps, %.3f s/step, %.0f s for the year\n' $ref_n $N "$(echo "$ref_n / $N" | bc -l)" $ref_year
printf 'ratio (reference / ours): %.1f\n' "$(echo "$ref_year / $ours" | bc -l)"
