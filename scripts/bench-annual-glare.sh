#!/bin/bash
# Benchmark of the annual glare study (crates/annual-glare): a full year at 10-minute steps,
# CIE clear sky with sun, the PV array of fixtures/annual seen from west of and above it
# (angular fisheye), at 256 x 256 and 512 x 512: our wall time against the reference's cost
# for the same study done the Radiance way (one gensky + oconv + rpict -ab 0 per daylight
# step), timed on NREF reference steps spread over the year and extrapolated to the year's
# daylight steps. Both run in this script, on the same machine, one after the other.
# Usage: scripts/bench-annual-glare.sh [NREF=20]   (run from anywhere; builds --release)
#        scripts/bench-annual-glare.sh --only 1000|256|fish|compact|4000|views|allpix [NREF]
# With ALLPIX=1 it also times our study shading every pixel at every step (-allpix: the
# trace-once method without skipping pixels that cannot glare), at 128 x 128 and hourly
# steps, against the reference's per-step cost at 128 x 128.
set -euo pipefail
cd "$(dirname "$0")/.."
ONLY=""
if [ "${1:-}" = --only ]; then
  ONLY=$2; SCALE=1; shift 2
fi
NREF=${1:-20}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/work/target-annual}
cargo build --release -q -p annual-glare
OURS=$CARGO_TARGET_DIR/release/annual-glare
eval "$(../shared/tools/radiance-ref)"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
SITE="-a 40 -o 105 -m 105"
VIEW="-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180"
SCENE=fixtures/annual/pv_array.rad
now() { date +%s.%N; }
# NREF daylight steps of a study's temporal CSV (every daylight cell counted, taken
# evenly over the year), one "month day hour" line each
moments() {
  awk -F, -v n="$NREF" -v total="$2" '
    NR==1 { for (i=4; i<=NF; i++) hdr[i]=$i; next }
    { for (i=4; i<=NF; i++) if ($i != "") { k++; if (k % int(total/n) == 0 && m < n) {
        split(hdr[i], hm, ":"); printf "%d %d %.10f\n", $2, $3, hm[1] + hm[2]/60; m++ } } }' "$1"
}
# the Radiance way at the moments of file $1 (scene $2, view $3, resolution $4): gensky +
# oconv + rpict -ab 0 per step; sets per (s/step) and refsteps
reference_steps() {
  local file=$1 scene=$2 view=$3 res=$4 t0 t1
  refsteps=$(wc -l < "$file")
  t0=$(now)
  while read -r mo dy hr; do
    "$R/gensky" $mo $dy $hr $SITE +s > "$TMP/sky.rad"
    "$R/oconv" "$TMP/sky.rad" fixtures/annual/skyenv.rad $scene > "$TMP/s.oct"
    "$R/rpict" -ab 0 -dj 0 -ps 1 -pj 0 $view -x $res -y $res "$TMP/s.oct" > "$TMP/s.hdr"
  done < "$file"
  t1=$(now)
  per=$(echo "($t1 - $t0) / $refsteps" | bc -l)
}

if [ "${SCALE:-0}" != 1 ]; then
for RES in 256 512; do
  # ours: the whole year
  t0=$(now)
  "$OURS" $VIEW -x $RES -y $RES $SITE -out "$TMP/ours$RES" $SCENE > "$TMP/ours$RES.txt"
  t1=$(now)
  ours=$(echo "$t1 - $t0" | bc -l)
  nday=$(awk -F'\t' '$1=="daylight_steps"{print $2; exit}' "$TMP/ours$RES.txt")
  srh=$(awk -F'\t' '$1=="sr_hours"{print $2; exit}' "$TMP/ours$RES.txt")
  win=$(awk -F'\t' '$1=="time_window"{print $2; exit}' "$TMP/ours$RES.txt")
  # the reference: NREF daylight steps spread over the year (every 10 minutes of the
  # CSV's daylight cells, taken evenly), each gensky + oconv + rpict
  moments "$TMP/ours$RES/design_temporal.csv" "$nday" > "$TMP/moments$RES"
  reference_steps "$TMP/moments$RES" $SCENE "$VIEW" $RES
  nref=$refsteps
  year=$(echo "$per * $nday" | bc -l)
  printf '%dx%d: ours %.1f s for %d daylight steps (sr-h %s, window %s); reference %.3f s/step over %d steps -> %.0f s (%.2f h) for the year; ratio %.0fx\n' \
    $RES $RES "$ours" "$nday" "$srh" "$win" "$per" "$nref" "$year" "$(echo "$year / 3600" | bc -l)" "$(echo "$year / $ours" | bc -l)"
done

fi

if [ "${ALLPIX:-0}" = 1 ]; then
  RES=128
  t0=$(now)
  "$OURS" $VIEW -x $RES -y $RES $SITE -step 60 -out "$TMP/fast" $SCENE > "$TMP/fast.txt"
  t1=$(now)
  "$OURS" $VIEW -x $RES -y $RES $SITE -step 60 -allpix -out "$TMP/all" $SCENE > "$TMP/all.txt"
  t2=$(now)
  nday=$(awk -F'\t' '$1=="daylight_steps"{print $2; exit}' "$TMP/all.txt")
  s1=$(awk -F'\t' '$1=="sr_hours"{print $2; exit}' "$TMP/fast.txt")
  s2=$(awk -F'\t' '$1=="sr_hours"{print $2; exit}' "$TMP/all.txt")
  head -n "$NREF" "$TMP/moments256" > "$TMP/m128"
  reference_steps "$TMP/m128" $SCENE "$VIEW" $RES
  fast=$(echo "$t1 - $t0" | bc -l); all=$(echo "$t2 - $t1" | bc -l)
  printf '128x128 hourly (%d daylight steps): ours %.2f s (sr-h %s), ours every pixel %.2f s (sr-h %s); reference %.3f s/step -> %.0f s; ratios %.0fx and %.1fx\n' \
    "$nday" "$fast" "$s1" "$all" "$s2" "$per" "$(echo "$per * $nday" | bc -l)" \
    "$(echo "$per * $nday / $fast" | bc -l)" "$(echo "$per * $nday / $all" | bc -l)"
fi

# Issue 18's cases (SCALE=1, or one of them alone with --only CASE): a perspective view
# filled by the PV field of fixtures/annual-scale/pv_field.rad (two ashik2 panel types,
# every pixel but a few a specular reflector) at 1000 x 1000 (--only 1000) and 256 x 256
# (--only 256), a 1000 x 1000 fisheye of it (--only fish), each a full 10-minute year,
# against the Radiance way (gensky + oconv + rpict -ab 0 -ps 1 per step, on NREF daylight
# steps of the study spread over the year, scaled to its daylight steps); the 1000 x 1000
# view compact (--only compact: -compact, no hits kept) and at 4000 x 4000 compact on
# hourly steps of 4 days in June (--only 4000); ten views of the field in one run against one
# (--only views, 256 x 256, a year); and the fast path's speed-up over -allpix (--only
# allpix, both on 4 days, 21 Mar/Jun/Sep/Dec, 256 x 256). Wall and CPU times and peak
# memory from /usr/bin/time -v.
# Usage: SCALE=1 scripts/bench-annual-glare.sh [NREF=20]
#        scripts/bench-annual-glare.sh --only 1000 [NREF=20]
if [ "${SCALE:-0}" = 1 ]; then
  FIELD=fixtures/annual-scale/pv_field.rad
  PERSP="-vtv -vp 60 -30 25 -vd 0 40 -25 -vu 0 0 1 -vh 40 -vv 30"
  FISH="-vta -vp 60 -30 25 -vd 0 40 -25 -vu 0 0 1 -vh 180 -vv 180"
  # ours under /usr/bin/time: sets wall, cpu (user + system) and mem (MB)
  timed() {
    local tag=$1; shift
    /usr/bin/time -v "$OURS" "$@" > "$TMP/$tag.txt" 2> "$TMP/$tag.time"
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/{n=split($2,t,":"); s=0; for(i=1;i<=n;i++) s=s*60+t[i]; print s}' "$TMP/$tag.time")
    cpu=$(awk -F': ' '/User time/{u=$2} /System time/{s=$2} END{print u+s}' "$TMP/$tag.time")
    mem=$(awk -F': ' '/Maximum resident/{print $2/1024}' "$TMP/$tag.time")
  }
  # the reference on NREF daylight steps of a study's temporal CSV: sets per (s/step)
  reference() {
    moments "$3" "$4" > "$TMP/moments"
    reference_steps "$TMP/moments" $FIELD "$1" "$2"
  }
  want() { [ -z "$ONLY" ] || [ "$ONLY" = "$1" ]; }
  for CASE in 1000 256 fish compact; do
    want $CASE || continue
    V=$PERSP; RES=1000; F=""
    [ $CASE = 256 ] && RES=256
    [ $CASE = fish ] && V=$FISH
    [ $CASE = compact ] && F=-compact
    timed $CASE $V -x $RES -y $RES $SITE $F -out "$TMP/$CASE" $FIELD
    nday=$(awk -F'\t' '$1=="daylight_steps"{print $2; exit}' "$TMP/$CASE.txt")
    srh=$(awk -F'\t' '$1=="sr_hours"{print $2; exit}' "$TMP/$CASE.txt")
    reference "$V" $RES "$TMP/$CASE/design_temporal.csv" "$nday"
    year=$(echo "$per * $nday" | bc -l)
    printf '%s %dx%d: ours %.1f s wall, %.1f s CPU, peak %.0f MB for %d daylight steps (sr-h %s); reference %.2f s/step over %d steps -> %.0f s (%.1f h) for the year; ratio %.0fx (wall), %.0fx (reference wall / our CPU), load %s\n' \
      $CASE $RES $RES "$wall" "$cpu" "$mem" "$nday" "$srh" "$per" "$refsteps" "$year" "$(echo "$year / 3600" | bc -l)" "$(echo "$year / $wall" | bc -l)" "$(echo "$year / $cpu" | bc -l)" "$(cut -d' ' -f1 /proc/loadavg)"
  done
  if want 4000; then
    # 4000 x 4000 compact, hourly steps of 4 days in June (-shard 43/91 of the year's
    # 8760 hourly steps: steps 4043..4138, 17-21 June): peak memory of the trace, the
    # index and the steps (a shard writes no pictures)
    timed 4000 $PERSP -x 4000 -y 4000 $SITE -step 60 -compact -shard 43/91 -out "$TMP/4000" $FIELD
    printf '4000x4000 compact, hourly, 17-21 June: %.1f s wall, %.1f s CPU, peak %.0f MB, load %s\n' "$wall" "$cpu" "$mem" "$(cut -d' ' -f1 /proc/loadavg)"
  fi
  if want views; then
    # ten views 1 m apart along x, each seeing the same field: one run of ten against one
    # run of the first alone, 256 x 256, a year
    VF=()
    for i in $(seq 0 9); do
      echo "rview -vtv -vp $((55 + i)) -30 25 -vd 0 40 -25 -vu 0 0 1 -vh 40 -vv 30" > "$TMP/w$i.vf"
      VF+=(-vf "$TMP/w$i.vf")
    done
    timed views1 -vf "$TMP/w0.vf" -x 256 -y 256 $SITE -out "$TMP/views1" $FIELD
    w1=$wall; c1=$cpu; m1=$mem
    timed views10 "${VF[@]}" -x 256 -y 256 $SITE -out "$TMP/views10" $FIELD
    nday=$(awk -F'\t' '$1=="daylight_steps"{print $2; exit}' "$TMP/views1.txt")
    reference "-vtv -vp 55 -30 25 -vd 0 40 -25 -vu 0 0 1 -vh 40 -vv 30" 256 "$TMP/views1/design_temporal.csv" "$nday"
    year=$(echo "$per * $nday * 10" | bc -l)
    printf 'views 256x256: 1 view %.1f s wall, %.1f s CPU, %.0f MB; 10 views %.1f s wall, %.1f s CPU, %.0f MB: 10 views cost %.2fx one (CPU), %.2fx (wall); reference 10 views %.0f s for the year (%.3f s/step over %d steps): ratio %.0fx (wall), load %s\n' \
      "$w1" "$c1" "$m1" "$wall" "$cpu" "$mem" "$(echo "$cpu / $c1" | bc -l)" "$(echo "$wall / $w1" | bc -l)" "$year" "$per" "$refsteps" "$(echo "$year / $wall" | bc -l)" "$(cut -d' ' -f1 /proc/loadavg)"
    cat "$TMP/views10/summary.txt"
  fi
  if want allpix; then
    # the fast path against -allpix: 4 days at 256 x 256 (the allpix year would take hours)
    for MODE in fast allpix; do
      F=""; [ $MODE = allpix ] && F=-allpix
      c=0; t0=$(now)
      for D in "3 21" "6 21" "9 21" "12 21"; do
        # one day: the study of that day only, through -shard over the 365 days of the year
        set -- $D
        doy=$((10#$(date -d "2021-$1-$2" +%j)))
        timed $MODE$doy $PERSP -x 256 -y 256 $SITE -shard $doy/365 $F -out "$TMP/$MODE$doy" $FIELD
        c=$(echo "$c + $cpu" | bc -l)
      done
      t1=$(now)
      eval "t_$MODE=$(echo "$t1 - $t0" | bc -l)"
      eval "c_$MODE=$c"
    done
    printf 'fast path %.1f s wall (%.1f s CPU), -allpix %.1f s wall (%.1f s CPU) on 4 days at 256x256: speed-up %.1fx (wall), %.1fx (CPU)\n' "$t_fast" "$c_fast" "$t_allpix" "$c_allpix" "$(echo "$t_allpix / $t_fast" | bc -l)" "$(echo "$c_allpix / $c_fast" | bc -l)"
  fi
fi
