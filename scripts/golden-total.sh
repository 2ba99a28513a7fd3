#!/usr/bin/env bash
# Golden outputs of the reference total (Radiance 6.0a) for rad-pictools' tests:
# fixtures/golden/total/ (see scripts/lib/golden-tool.sh for the files kept).
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/total
source scripts/lib/golden-tool.sh
T=fixtures/total
g() { golden "$@"; }
g sum file - total $T/columns.txt
g stdin file $T/columns.txt total
g mean file - total -m $T/columns.txt
g product file - total -p $T/columns.txt
g geomean file - total -m -p $T/columns.txt
g max file - total -u $T/columns.txt
g min file - total -l $T/columns.txt
g power2 file - total -s2 $T/columns.txt
g rms file - total -m -s2 $T/columns.txt
g power-neg file - total -m -s-1.5 $T/columns.txt
g count file - total -7 $T/columns.txt
g running file - total -7 -r $T/columns.txt
g running-mean file - total -m -13 -r $T/columns.txt
g in-limit file - total -in 25 $T/columns.txt
g out-limit file - total -5 -on 3 $T/columns.txt $T/columns.txt
g two-files file - total $T/columns.txt $T/ragged.txt
g ragged file - total $T/ragged.txt
g ragged-mean file - total -m $T/ragged.txt
g ragged-product file - total -p $T/ragged.txt
g blocks file - total $T/blocks.txt
g blocks-running file - total -r $T/blocks.txt
g colon file - total -t: $T/colon.txt
g colon-max file - total -t: -u $T/colon.txt
g colon-min-mean file - total -t: -l -m $T/colon.txt
g floats file - total -if $T/floats.bin
g floats3 file - total -if3 $T/floats.bin
g floats3-mean file - total -m -if3 $T/floats.bin
g floats-blocks file - total -if4 -10 $T/floats.bin
g doubles2 file - total -id2 $T/doubles.bin
g doubles-out hash - total -id2 -od $T/doubles.bin
g floats-out hash - total -if3 -of -5 $T/floats.bin
g ascii-in-out file - total -if3 -ia -oa $T/columns.txt
g wide hash "|python3 -c \"print(' '.join(str(i % 97) for i in range(9000)));print(' '.join(str(i*7 % 13) for i in range(9000)))\"" total
g long file "|python3 -c \"print('1 ' * 70000);print('2 3')\"" total
g toggles file - total -m -m -r -r -3 $T/columns.txt
g sub-running file - total -s1 -r -50 $T/columns.txt
# bad input
g bad-open file - total $T/nonexistent.txt $T/ragged.txt
g bad-usage file - total -q $T/columns.txt
g bad-avg-max file - total -m -u $T/columns.txt
g bad-avg-min file - total -l -m $T/columns.txt
g bad-columns file - total -if9000 $T/floats.bin
g bad-oformat file - total -ox $T/columns.txt
echo "total: $(wc -l < "$G/manifest.tsv") goldens"
