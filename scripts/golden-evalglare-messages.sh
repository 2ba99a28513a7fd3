#!/usr/bin/env bash
# evalglare 3.06's messages, each with its exit status and what it writes to stdout, for
# evalglare-rs's tests: fixtures/golden/evalglare-messages/ (see scripts/lib/golden-tool.sh).
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/evalglare-messages
source scripts/lib/golden-tool.sh
P=fixtures/pictures
g() { golden "$@"; }
g view-incomplete file - evalglare -vv 180 $P/render-vta.hdr
g cannot-open file - evalglare fixtures/pictures/nonexistent.hdr
g task-outside file - evalglare -vta -vh 180 -vv 180 -T 1000 1000 1 $P/render-vta.hdr
g not-a-picture file - evalglare fixtures/pictures/SOURCES.md
g empty-stdin file - evalglare
g no-view file - evalglare $P/tiny.hdr
g parallel-view file - evalglare -vtl -vh 180 -vv 180 $P/render-vta.hdr
g mask-missing file - evalglare -A fixtures/pictures/nonexistent-mask.hdr $P/render-vta.hdr
g mask-size file - evalglare -A $P/tiny.hdr $P/render-vta.hdr
M=fixtures/glare/messages
R=fixtures/glare/room-vta.hdr
# The usage text (unknown options, a -v option that is neither a view option nor -vf).
g usage-unknown-option file - evalglare -Z $R
g usage-unknown-option-alone file - evalglare -Z
g usage-unknown-after-options file - evalglare -d -b 2000 -% $R
g usage-view-letter file - evalglare -vq $R
g usage-view-bad-value file - evalglare -vh wide $R
g usage-view-type file - evalglare -vtx $R
# -v alone prints the release name on stdout; -a is refused on stdout.
g version file - evalglare -v
g version-before-picture file - evalglare -d -v $R
g age-refused file - evalglare -a 20 $R
# View files.
g viewfile-missing file - evalglare -vf $M/nonexistent.vf $R
g viewfile-bad file - evalglare -vf $M/noview.vf $R
g viewfile-no-name file - evalglare -vf
g viewfile-override file - evalglare -vf $M/fisheye.vf $P/tiny.hdr
# Checks before and after reading the picture.
g mask-and-zones file - evalglare -A fixtures/glare/synthetic-mask.hdr -l 150 150 0.3 fixtures/glare/synthetic-vta.hdr
g mask-and-two-zones file - evalglare -A fixtures/glare/synthetic-mask.hdr -L 150 150 0.3 0.6 $P/nonexistent.hdr
g user-view-zero-direction file - evalglare -vta -vh 180 -vv 180 -vd 0 0 0 $R
g user-view-up-parallel file - evalglare -vta -vh 180 -vv 180 -vd 0 0 1 -vu 0 0 1 $R
g user-view-too-wide file - evalglare -vtv -vh 200 -vv 180 $R
g user-view-no-sizes file - evalglare -vta $R
g patch-mode-perspective file - evalglare -z 25 1 fixtures/glare/room-vtv.hdr
g cut-view-type file - evalglare -G 5 $R
g cut-view-type-picture file - evalglare -g 7 -c $P/nonexistent-out.hdr $R
g task-outside-negative file - evalglare -t -5 10 0.3 $R
g search-radius-1px file - evalglare $P/render-vta.hdr
g search-radius-3px file - evalglare -r 0.05 $R
g low-light-notices file - evalglare -i 50 -x -b 1e9 $R
g perspective-warning file - evalglare fixtures/glare/room-vtv.hdr
g view-on-picture-without-view file - evalglare -vta -vh 180 -vv 180 $P/tiny.hdr
g viewfile-override-header file - evalglare -vf $M/fisheye.vf $R
g viewfile-then-options file - evalglare -vf $M/fisheye.vf -vh 170 -vv 170 $R
g stdin-picture file $R evalglare -d
g stdin-no-view file $P/tiny.hdr evalglare
g second-picture-ignored file - evalglare $R $P/nonexistent.hdr
g option-after-picture-ignored file - evalglare $R -Z
# Pictures that end early (the row of the failing scanline), and one whose resolution
# line is not one.
head -c 3000 fixtures/glare/room-vta.hdr > $M/truncated.hdr
printf '#?RADIANCE\nVIEW= -vta -vh 180 -vv 180\n\n+Y 20 +X 30\n' > $M/no-pixels-up.hdr
printf '#?RADIANCE\nVIEW= -vta -vh 180 -vv 180\n\n-Y 20 +X 30\nabc' > $M/short-pixels.hdr
printf '#?RADIANCE\nVIEW= -vta -vh 180 -vv 180\n\nnonsense\n' > $M/no-resolution.hdr
g truncated file - evalglare -d $M/truncated.hdr
g no-pixels-bottom-up file - evalglare $M/no-pixels-up.hdr
g short-pixels file - evalglare $M/short-pixels.hdr
g no-resolution file - evalglare $M/no-resolution.hdr
echo "evalglare messages: $(wc -l < "$G/manifest.tsv") goldens"
