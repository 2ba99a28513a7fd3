#!/usr/bin/env bash
# Golden outputs of the reference pfilt (Radiance 6.0a) on hyperspectral pictures
# (FORMAT=Radiance_spectra, NCOMP= samples, WAVELENGTH_SPLITS=) for rad-pictools' tests:
# fixtures/golden/pfilt-spectral/ (see scripts/lib/golden-tool.sh for the files kept).
# The pictures are written by scripts/spectral-pictures.py into $G/pictures/.
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/pfilt-spectral
source scripts/lib/golden-tool.sh
export RAYPATH=.:$RADIANCE_REF_LIB
Q=$G/pictures
mkdir -p "$Q"
python3 scripts/spectral-pictures.py "$Q"
g() { golden "$@"; }
for f in s4 s6 s8 s12 s18 s24 s5-nosplits s7-ir s9-reversed s10-wide s30 s8-view; do
    g "$f-plain" file - pfilt $Q/$f.hdr
    g "$f-one-pass" file - pfilt -1 $Q/$f.hdr
    g "$f-box" file - pfilt -x /2 -y /2 $Q/$f.hdr
    g "$f-gauss" file - pfilt -x /2 -y /2 -r .6 $Q/$f.hdr
    g "$f-stars" file - pfilt -n 8 $Q/$f.hdr
    # -m with fewer output rows than its window (2*orad+1) crashes 6.0a (see README):
    # the small pictures are filtered at their size with a smaller radius
    case $f in
        s5-nosplits|s30|s8-view) g "$f-thresh" file - pfilt -m .3 -r .3 $Q/$f.hdr ;;
        *) g "$f-thresh" file - pfilt -m .3 -x /2 -y /2 $Q/$f.hdr ;;
    esac
done
g s8-lamp file - pfilt -1 -t halogen $Q/s8.hdr
g s8-channels file - pfilt -er 2 -eb .5 -x 15 -y 9 $Q/s8.hdr
g s8-stars-gauss file - pfilt -n 6 -h 20 -x /2 -y /2 -r .8 $Q/s8.hdr
g s6-enlarge file - pfilt -x 50 -y 33 -r .6 $Q/s6.hdr
g s12-aspect file - pfilt -p 2 -x 20 -y 20 $Q/s12.hdr
g s24-stdin file $Q/s24.hdr pfilt -x /2 -y /2
# bad input: 6.0a's messages
g bad-narrow file - pfilt $Q/s4-narrow.hdr
g bad-ncomp3-spectra file - pfilt $Q/s3-spectra.hdr
g bad-ncomp5-rgbe file - pfilt $Q/s5-rgbe.hdr
g bad-ncomp2 file - pfilt $Q/s2.hdr
g bad-truncated file - pfilt $Q/s6-trunc.hdr
g bad-truncated-one-pass file - pfilt -1 $Q/s6-trunc.hdr
cat > "$Q/SOURCES.md" <<'SRC'
# Hyperspectral test pictures of pfilt's spectral goldens

Written by `scripts/spectral-pictures.py` (ours, not Radiance's; 6.0a's rpict does not
write spectral pictures): 6.0a's FORMAT=Radiance_spectra with NCOMP= samples and
WAVELENGTH_SPLITS=, smooth spectra over a gradient with a small bright source. s4 ... s24
and s30 (more than 6.0a's 24 samples), s5-nosplits (no WAVELENGTH_SPLITS=), s7-ir (a
range above the RGB peaks), s9-reversed (the range given short to long), s10-wide,
s8-view (a 360 degree cylindrical view, EXPOSURE= and PIXASPECT=); refused or cut short
by 6.0a: s4-narrow (a 40 nm range), s3-spectra, s5-rgbe, s2, s6-trunc.
SRC
echo "pfilt-spectral: $(wc -l < $G/manifest.tsv) goldens"
