#!/bin/sh
# A signature sweep of 10^6 CSV rows (1000 aspects x 1000 frequencies, VV) written as CSV and as
# HDF5 by `grecosim rcs`, the HDF5 read back by h5dump and compared value for value with the CSV
# (S re and im, h5dump's 17 digits printed as the CSV's %.10e); prints both sizes and run times.
# Too slow for `make test` (about a minute on 2 cores); docs/formats.md quotes its output.
#   sh tools/h5-million.sh [BUILD]
set -e
build=${1:-build}
G=$build/grecosim
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
args="--target plate:a=1,b=1 --res 128 --freq 1e9:1.999e9:1e6 --theta 0:49.95:0.05 --phi 0 --pol VV"
t0=$(date +%s.%N)
$G rcs $args --out "$d/s.csv" --quiet
t1=$(date +%s.%N)
$G rcs $args --out "$d/s.h5" --quiet
t2=$(date +%s.%N)
rows=$(($(wc -l < "$d/s.csv") - 1))
csv=$(wc -c < "$d/s.csv")
h5=$(wc -c < "$d/s.h5")
h5dump -y -w 0 -m %.17g -d /S "$d/s.h5" | awk '/DATA \{/ {on = 1; next} on && /}/ {exit}
    on { gsub(/[ ,]/, ""); if ($0 != "") { v[n++] = $0 } }
    END { for (i = 0; i < n; i += 2) printf "%.10e,%.10e\n", v[i], v[i + 1] }' > "$d/h5.txt"
t3=$(date +%s.%N)
tail -n +2 "$d/s.csv" | cut -d, -f7,8 > "$d/csv.txt"
n=$(wc -l < "$d/h5.txt")
if cmp -s "$d/h5.txt" "$d/csv.txt"; then same=yes; else same=no; fi
echo "rows: $rows CSV rows ($n values of S read back by h5dump)"
echo "equal (re, im to 10 digits): $same"
echo "CSV:  $csv bytes, written in $(echo "$t1 - $t0" | bc) s (the sweep included)"
echo "HDF5: $h5 bytes, written in $(echo "$t2 - $t1" | bc) s (the sweep included); h5dump read-back $(echo "$t3 - $t2" | bc) s"
echo "HDF5 / CSV size: $(echo "scale=3; $h5 / $csv" | bc)"
h5dump -p -H -d /S "$d/s.h5" | grep -E "CHUNKED|^ *SIZE [0-9]" | sed 's/^ */\/S: /'
[ "$same" = yes ]
