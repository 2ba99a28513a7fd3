#!/bin/sh
# The measured-data numbers of README's "Calibration" section: rad-calibrate on the MIDC
# Golden clear day, the Alamosa SOLRAD day (Golden's turbidity, no refit), the calibrated
# fisheye photograph against two pictures derived from it, the time of an image
# calibration of two 1000 x 1000 pictures, and the item-5 tests' numbers. The derived
# pictures are made with the reference Radiance (pfilt, pcomb, getinfo). Results in
# ${OUT:-out/calibrate}. The airport before/after is scripts' last step (slow: minutes).
set -eu
cd "$(dirname "$0")/.."
OUT=${OUT:-out/calibrate}
mkdir -p "$OUT"
eval "$(/work/shared/tools/radiance-ref)"
R=$RADIANCE_REF_BIN
cargo build --release -p rad-calibrate --bin rad-calibrate --example airport_sun
B=target/release/rad-calibrate
M=fixtures/measured
echo "== Golden 2018-10-18, clear minutes"
$B sun --measured $M/midc-srrl-golden-2018-10-18.csv --site 39.742 105.18 105 1829 \
    --clear-only --report "$OUT/golden.json" --plot "$OUT/golden.png"
echo "== Alamosa 2016-01-01, clear minutes, Golden's turbidity"
$B sun --measured $M/solrad-alamosa-2016-01-01.dat --format solrad \
    --site 37.70 105.92 105 2317 --clear-only --turbidity 2.888 \
    --report "$OUT/alamosa.json" --plot "$OUT/alamosa.png"
P=/work/shared/data/measured/evalglare-fisheye-2003-11-04.hdr
$R/pfilt -x /4 -y /4 $P | $R/pfilt -x 786 -y 786 > "$OUT/photo-quarter.hdr"
$R/pcomb -e 'ro=ri(1)^0.9;go=gi(1)^0.9;bo=bi(1)^0.9' $P > "$OUT/photo-gamma.hdr"
echo "== photo against its quarter-resolution copy"
$B image --measured $P --simulated "$OUT/photo-quarter.hdr" \
    --report "$OUT/photo-quarter.json" --plot "$OUT/photo-quarter.png"
echo "== photo against itself to the power 0.9"
$B image --measured $P --simulated "$OUT/photo-gamma.hdr" \
    --report "$OUT/photo-gamma.json" --plot "$OUT/photo-gamma.png"
$R/pcomb -x 1000 -y 1000 -e 'v=10^(2+1.5*sin(x/37)*cos(y/23));ro=v/179;go=v/179;bo=v/179' \
    | $R/getinfo -a "VIEW= -vtv -vh 60 -vv 60" > "$OUT/sim1000.hdr"
$R/pcomb -x 1000 -y 1000 -e 'r2=((x-500)^2+(y-500)^2)/250000;v=10^(2+1.5*sin(x/37)*cos(y/23))*(1-.2*r2-.05*r2*r2)*(1+.04*(rand(x*1013+y)-.5));ro=v/179;go=v/179;bo=v/179' \
    | $R/getinfo -a "VIEW= -vtv -vh 60 -vv 60" > "$OUT/meas1000.hdr"
echo "== 1000 x 1000 image calibration (vignetting put in)"
/usr/bin/time -f "%e s wall, %U s user, %M KB" $B image --measured "$OUT/meas1000.hdr" \
    --simulated "$OUT/sim1000.hdr" --report "$OUT/img1000.json" --plot "$OUT/img1000.png"
echo "== item 5: undeclared effects"
cargo test --release -p rad-calibrate --test undeclared -- --nocapture 2>&1 | grep -E "effects|noise:"
echo "== airport: annual sr-h with gensky's sun and the attenuated sun (81 m)"
target/release/examples/airport_sun fixtures/airport/study.toml 81 2.888 4.0
