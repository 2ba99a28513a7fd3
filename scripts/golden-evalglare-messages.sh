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
echo "evalglare messages: $(wc -l < "$G/manifest.tsv") goldens"
