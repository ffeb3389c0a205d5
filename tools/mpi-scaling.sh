#!/bin/sh
# Wall time and CPU time (user + sys of every process) of one rcs sweep against the number of MPI
# ranks (docs/scaling.md): np = 1, 2, 3 with T threads per rank (default 1), each the median of R
# runs (default 5), and the same sweep as a
# plain process with T and 2T threads; every CSV compared with the plain run's (they must be
# identical).  Needs a WITH_MPI build and Open MPI's mpirun.
#   sh tools/mpi-scaling.sh [BUILD] [T] [R]
set -e
build=${1:-build}
T=${2:-1}
R=${3:-5}
G=$build/grecosim
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
args="--target sphere:r=0.5 --freq 10e9:11e9:0.5e9 --theta 0:90:1 --phi 0 --pol all"
median() { sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
run() { # label, command...: the medians of wall time and of CPU time (user + sys, all processes)
    label=$1; shift
    i=0
    : > "$d/t"
    : > "$d/c"
    while [ $i -lt "$R" ]; do
        /usr/bin/time -f "%e %U %S" -o "$d/one" "$@" > /dev/null
        awk '{print $1 > "'"$d/t"'"; print $2 + $3 > "'"$d/c"'"}' "$d/one"
        cat "$d/t" >> "$d/ta"; cat "$d/c" >> "$d/ca"
        i=$((i + 1))
    done
    echo "$label: wall median $(median < "$d/ta") s, CPU median $(median < "$d/ca") s, of $R (wall $(tr '\n' ' ' < "$d/ta")s)"
    rm -f "$d/ta" "$d/ca"
}
echo "sweep: rcs $args ($(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
run "plain process, --threads $T" $G rcs $args --threads "$T" --out "$d/ref.csv"
run "plain process, --threads $((2 * T))" $G rcs $args --threads $((2 * T)) --out "$d/ref2.csv"
for np in 1 2 3; do
    run "mpirun -np $np, --threads $T per rank" mpirun --oversubscribe --bind-to none -np $np $G rcs $args --threads "$T" --out "$d/np$np.csv"
    cmp -s "$d/np$np.csv" "$d/ref.csv" && echo "  rows identical to the plain run's" || { echo "  ROWS DIFFER"; exit 1; }
done
