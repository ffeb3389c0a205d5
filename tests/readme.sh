#!/bin/sh
# test_readme: every `build/grecosim ...` command of README.md (its indented code blocks, with
# continuation lines), run verbatim from the source tree, except that an argument naming a file
# without a folder (plate.csv, almond.trc: what the commands write, and read back) is put in a
# temporary folder, and `preview` (interactive) gets `--frames 2`, under xvfb-run without a
# display.  A command needing a library this build lacks (OpenCL, OSMesa, OpenEXR, GLFW) is
# skipped and counted.  Each must exit 0.  Copied to BUILD/tests/test_readme by the Makefile.
src='@SRC@'
build=${GS_BUILD:-build}
case $build in /*) ;; *) build=$src/$build ;; esac
cd "$src" || exit 1
[ "$build" = "$src/build" ] || { echo "skip: the README's commands use build/; this build is $build"; exit 77; }
tmp=$(mktemp -d /tmp/gs-readme.XXXXXX) || exit 1
trap 'rm -rf "$tmp"' EXIT
features=$(cat "$build/features" 2>/dev/null)
has() { case " $features " in *" $1=yes "*) return 0 ;; esac; return 1; }
# the commands, one per line: indented lines from "build/grecosim", joined over trailing '\',
# comments dropped
awk '/^    build\/grecosim / { cmd = ""; on = 1 }
     on { line = $0; sub(/^ +/, "", line); cont = sub(/\\$/, "", line);
          sub(/ +#.*$/, "", line); cmd = cmd line; if (!cont) { print cmd; on = 0 } }' README.md > "$tmp/cmds"
n=0 pass=0 fail=0 skip=0
while IFS= read -r c; do
    n=$((n + 1))
    need=""
    case "$c" in *"--compute opencl"*) has opencl || need=OpenCL ;; esac
    case "$c" in *osmesa*) has osmesa || need=OSMesa ;; esac
    case "$c" in *.exr*) has openexr || need=OpenEXR ;; esac
    case "$c" in *.h5*) has hdf5 || need=HDF5 ;; esac
    pre=""
    case "$c" in
    *" preview "*)
        has glfw || need=GLFW
        c="$c --frames 2"
        if [ -z "${DISPLAY:-}" ]; then
            command -v xvfb-run >/dev/null 2>&1 || need="a display or xvfb-run"
            pre="xvfb-run -a -s '-screen 0 1024x768x24'"
        fi ;;
    esac
    if [ -n "$need" ]; then
        echo "skip ($need not in this build): $c"
        skip=$((skip + 1))
        continue
    fi
    # bare file names -> the temporary folder
    run=""
    for a in $c; do
        case "$a" in
        */*) ;;
        *.csv | *.svg | *.png | *.ppm | *.pgm | *.exr | *.trc | *.vcd | *.json | *.stl | *.obj | *.igs | *.h5) a="$tmp/$a" ;;
        esac
        run="$run $a"
    done
    t0=$(date +%s.%N)
    eval "$pre $run" > "$tmp/out" 2>&1
    rc=$?
    t1=$(date +%s.%N)
    secs=$(echo "$t0 $t1" | awk '{ printf "%.1f", $2 - $1 }')
    if [ $rc -eq 0 ]; then
        pass=$((pass + 1))
        echo "ok (${secs} s, $(wc -l < "$tmp/out") lines): $c"
    else
        fail=$((fail + 1))
        echo "FAIL (exit $rc): $c"
        tail -3 "$tmp/out" | sed 's/^/    /'
    fi
done < "$tmp/cmds"
echo "README.md: $n commands, $pass ran, $fail failed, $skip skipped (library missing)"
[ "$n" -ge 20 ] && [ "$fail" -eq 0 ] || exit 1
exit 0
