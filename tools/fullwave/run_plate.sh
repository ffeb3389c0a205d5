#!/bin/sh
# Full-wave (openEMS FDTD) monostatic RCS of the 0.3 m square plate at 3 GHz, principal plane,
# both polarisations: one process per aspect (openems_rcs.py runs one simulation per call).
# usage: tools/fullwave/run_plate.sh OUT.csv [THREADS]
out=${1:?usage: run_plate.sh OUT.csv [THREADS]}
thr=${2:-2}
here=$(dirname "$0")
for pol in VV HH; do
    for t in 0 10 20 30 40 50 60 70 80; do
        /usr/bin/python3 "$here/openems_rcs.py" plate 0.3 3e9 "$t" 0 "$pol" "$thr" 2>/dev/null | grep '^plate' >> "$out"
    done
done
