#!/bin/sh
# test_install: `make install DESTDIR=... PREFIX=/opt/grecosim`, then the installed tree used with
# the source tree out of reach (a private mount namespace with an empty tmpfs over it, where
# unshare allows; else under strace, checking no path of the source tree is opened), from another
# directory: hwbench --calibration, rcs --target almond --machine vgx --compute opencl (rows equal
# to the build tree's), preview under Xvfb, docs/library.md's example built with pkg-config
# (output equal to the build tree's example), the man pages and the bash completion against every
# command and flag of --help, the exported symbols against the public headers; then `make
# uninstall` leaves no file.  Copied to BUILD/tests/test_install by the Makefile (@SRC@, @SANITIZE@).
src='@SRC@'
san='@SANITIZE@'
build=${GS_BUILD:-build}
case $build in /*) ;; *) build=$src/$build ;; esac
fails=0
check() { # COND-EXIT-STATUS MESSAGE
    if [ "$1" -eq 0 ]; then echo "ok: $2"; else echo "FAIL: $2"; fails=$((fails + 1)); fi
}
[ -n "$san" ] && { echo "skip: sanitizer build (SANITIZE=$san): the installed tree is tested in the normal build"; exit 77; }
command -v make >/dev/null 2>&1 || { echo "skip: no make"; exit 77; }
tmp=$(mktemp -d /tmp/gs-install.XXXXXX) || exit 1
trap 'rm -rf "$tmp"' EXIT
stage=$tmp/stage prefix=/opt/grecosim
P=$stage$prefix
features=$(cat "$build/features" 2>/dev/null)
has() { case " $features " in *" $1=yes "*) return 0 ;; esac; return 1; }

make -s -C "$src" NODEPS=1 BUILD="$build" install DESTDIR="$stage" PREFIX="$prefix" > "$tmp/install.log" 2>&1
check $? "make install DESTDIR=$stage PREFIX=$prefix"
for f in bin/grecosim lib/libgrecosim.a lib/libgrecosim.so lib/pkgconfig/grecosim.pc include/grecosim/run.h \
         include/grecosim/data.h share/grecosim/machines/vgx.ini share/grecosim/machines/calibration.txt \
         share/grecosim/kernels/po.cl share/man/man1/grecosim.1 share/man/man1/grecosim-rcs.1 \
         share/bash-completion/completions/grecosim; do
    [ -e "$P/$f" ]; check $? "installed $f"
done

# ---- the shared library: soname, and only symbols the public headers name ----
soname=$(readelf -d "$P/lib/libgrecosim.so" 2>/dev/null | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')
[ "$soname" = libgrecosim.so.0 ] && [ -e "$P/lib/$soname" ]; check $? "soname '$soname' (want libgrecosim.so.0), installed"
cat "$src"/include/grecosim/*.h | tr -c 'A-Za-z0-9_' '\n' | sort -u > "$tmp/names"
nm -D --defined-only "$P/lib/libgrecosim.so" | awk '$2 != "A" { sub(/@.*/, "", $3); print $3 }' | sort -u > "$tmp/exported"
nm -g --defined-only "$P/lib/libgrecosim.a" 2>/dev/null | awk 'NF == 3 && $2 ~ /^[TDRB]$/ { print $3 }' | sort -u > "$tmp/defined"
nexp=$(wc -l < "$tmp/exported") ndef=$(wc -l < "$tmp/defined")
bad=$(comm -23 "$tmp/exported" "$tmp/names" | head -5 | tr '\n' ' ')
hidden=$(comm -23 "$tmp/defined" "$tmp/names" | wc -l)
leak=$(comm -23 "$tmp/defined" "$tmp/names" | comm -12 - "$tmp/exported" | wc -l)
[ -z "$bad" ] && [ "$nexp" -gt 100 ] && [ "$leak" -eq 0 ]
check $? "libgrecosim.so exports $nexp symbols, all named in include/grecosim/ (not: '$bad'); $hidden of the $ndef global symbols of libgrecosim.a are internal and $leak of them exported"

# ---- man pages and completion list every command and flag of --help ----
bin=$P/bin/grecosim
cmds=$("$bin" --help | awk '/^commands:/ { on = 1; next } on && /^$/ { exit } on { print $1 }')
missing=""
nflags=0
for c in $cmds; do
    man=$P/share/man/man1/grecosim-$c.1
    [ -f "$man" ] || { missing="$missing $c(page)"; continue; }
    grep -q "grecosim\\\\-$c" "$P/share/man/man1/grecosim.1" || missing="$missing $c(grecosim.1)"
    opts=" $(sed -n "s/^ *$c) opts=\"\(.*\)\" ;;\$/\1/p" "$P/share/bash-completion/completions/grecosim") "
    [ "$opts" != "  " ] || missing="$missing $c(completion)"
    for fl in $("$bin" "$c" --help | awk '/^options:/ { on = 1; next } on && /^  --/ { print $1 }'); do
        nflags=$((nflags + 1))
        manfl=$(printf '%s' "$fl" | sed 's/-/\\\\-/g')
        grep -q "^\.B \"$manfl" "$man" || missing="$missing $c:$fl(man)"
        case $opts in *" $fl "*) ;; *) missing="$missing $c:$fl(completion)" ;; esac
    done
done
ncmd=$(echo $cmds | wc -w)
[ -z "$missing" ] && [ "$ncmd" -ge 10 ] && [ "$nflags" -ge 100 ]
check $? "man pages and bash completion: $ncmd commands, $nflags flags of --help, missing:${missing:- none}"
if command -v bash >/dev/null 2>&1; then
    got=$(bash -c ". '$P/share/bash-completion/completions/grecosim'; COMP_WORDS=(grecosim rcs --mach); COMP_CWORD=2; _grecosim; echo \${COMPREPLY[*]}")
    [ "$got" = --machine ]; check $? "bash completion of 'grecosim rcs --mach': '$got' (want --machine)"
fi

# ---- reference results from the build tree, before it is hidden ----
compute=c
has opencl && compute=opencl
rcsargs="rcs --target almond --freq 9.92GHz --theta 90 --phi 0:30:15 --pol VV,HH --machine vgx --renderer sim --compute $compute --threads 1"
(cd "$tmp" && "$build/grecosim" $rcsargs > "$tmp/rcs-tree.csv" 2> "$tmp/rcs-tree.err")
check $? "build tree: grecosim $rcsargs"
"$build/examples/rcs_sweep" plate:a=0.3,b=0.3 0:60:30 0 10e9 > "$tmp/ex-tree.txt"
check $? "build tree: build/examples/rcs_sweep plate:a=0.3,b=0.3 0:60:30 0 10e9"
pyline="import grecosim; print(grecosim.rcs(target='sphere:r=1', freq=3e9, theta=0, phi=0))"
"$build/grecosim" rcs --target sphere:r=1 --freq 3e9 --theta 0 --phi 0 | cut -d, -f1-8 > "$tmp/py-tree.txt"
pysite=$(ls -d "$P"/lib/python*/site-packages 2>/dev/null | head -1)
mkdir -p "$tmp/work" "$tmp/cache"
cp "$src/docs/examples/rcs_sweep.c" "$tmp/work/"

# ---- the installed tree, with the source tree out of reach ----
cat > "$tmp/installed.sh" <<EOS
set -u
cd "$tmp/work"
unset GRECOSIM_DATA GRECOSIM_KERNELS GS_CL_CACHE
export XDG_CACHE_HOME="$tmp/cache" PATH="$P/bin:\$PATH"
ls "$src" 2>/dev/null | head -1 > src-visible.txt
grecosim hwbench --calibration > cal.txt; echo \$? > cal.rc
grecosim $rcsargs > rcs.csv 2> rcs.err; echo \$? > rcs.rc
if [ -n "\${DISPLAY:-}" ]; then pre=""; elif command -v xvfb-run >/dev/null 2>&1; then pre="xvfb-run -a -s '-screen 0 640x480x24'"; else pre=none; fi
if [ "\$pre" != none ]; then
    eval "\$pre grecosim preview --target almond --freq 9.92e9 --res 64 --size 320x240 --frames 2 --machine vgx --screenshot shot.ppm" > preview.txt 2>&1
    echo \$? > preview.rc
fi
export PKG_CONFIG_PATH="$P/lib/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$stage"
pkg-config --cflags --libs grecosim > pc.txt 2>&1 && \
    cc -std=c11 rcs_sweep.c \$(pkg-config --cflags --libs grecosim) -lm -o rcs_sweep > cc.txt 2>&1
echo \$? > cc.rc
LD_LIBRARY_PATH="$P/lib" ./rcs_sweep plate:a=0.3,b=0.3 0:60:30 0 10e9 > ex.txt 2>&1; echo \$? > ex.rc
LD_LIBRARY_PATH="$P/lib" ldd ./rcs_sweep 2>/dev/null | grep libgrecosim > ldd.txt
if [ -n "$pysite" ] && command -v python3 >/dev/null 2>&1; then
    unset GRECOSIM_LIB
    PYTHONPATH="$pysite" python3 -c "$pyline" > py.txt 2>&1; echo \$? > py.rc
    PYTHONPATH="$pysite" python3 -c "import grecosim; print(grecosim.library_path)" > pylib.txt 2>&1
fi
EOS
how=""
if unshare -rm true 2>/dev/null; then
    unshare -rm sh -c "mount -t tmpfs none '$src' && sh '$tmp/installed.sh'"
    how="unshare: an empty tmpfs mounted over $src"
    [ ! -s "$tmp/work/src-visible.txt" ]; check $? "the source tree $src is empty inside the namespace"
elif command -v strace >/dev/null 2>&1; then
    strace -f -e trace=file -o "$tmp/strace.log" sh "$tmp/installed.sh"
    how="strace: no file under $src opened"
    n=$(grep -v "^[0-9]* *\(chdir\|execve\)" "$tmp/strace.log" | grep -c "\"$src/")
    [ "$n" -eq 0 ]; check $? "strace: $n accesses to paths under $src by the installed tree"
else
    sh "$tmp/installed.sh"
    how="no unshare or strace here: ran from $tmp/work without proof that $src was not read"
fi
echo "the installed tree run as: $how"
w=$tmp/work
[ "$(cat "$w/cal.rc")" = 0 ] && grep -q "0 outside" "$w/cal.txt"
check $? "installed: grecosim hwbench --calibration: $(tail -1 "$w/cal.txt")"
[ "$(cat "$w/rcs.rc")" = 0 ] && cmp -s "$w/rcs.csv" "$tmp/rcs-tree.csv"
check $? "installed: grecosim $rcsargs: $(($(wc -l < "$w/rcs.csv") - 1)) rows, identical to the build tree's ($(cat "$w/rcs.err" | tr '\n' ' '))"
if [ "$compute" = opencl ]; then
    n=$(grep -c "^grecosim: OpenCL: " "$w/rcs.err")
    [ "$n" -eq 1 ]; check $? "--compute opencl names its platform and device $n time(s) (want 1)"
    ls "$tmp/cache/grecosim"/po-*.bin >/dev/null 2>&1; check $? "OpenCL binary cache in \$XDG_CACHE_HOME/grecosim: $(ls "$tmp/cache/grecosim" 2>/dev/null | tr '\n' ' ')"
fi
if [ -f "$w/preview.rc" ] && has glfw; then
    [ "$(cat "$w/preview.rc")" = 0 ] && [ -s "$w/shot.ppm" ]
    check $? "installed: grecosim preview --frames 2 --screenshot under Xvfb: $(tail -1 "$w/preview.txt")"
else
    echo "note: preview not run (no GLFW in this build or no display/xvfb-run)"
fi
[ "$(cat "$w/cc.rc")" = 0 ]; check $? "cc rcs_sweep.c \$(pkg-config --cflags --libs grecosim): $(cat "$w/pc.txt") $(cat "$w/cc.txt")"
[ "$(cat "$w/ex.rc")" = 0 ] && cmp -s "$w/ex.txt" "$tmp/ex-tree.txt"
check $? "the pkg-config build of docs/examples/rcs_sweep.c prints the build tree example's rows: $(tr '\n' ' ' < "$w/ex.txt")"
grep -q "$P/lib/libgrecosim.so.0" "$w/ldd.txt"; check $? "it runs on the installed shared library: $(cat "$w/ldd.txt")"

if [ -f "$w/py.rc" ]; then
    [ "$(cat "$w/py.rc")" = 0 ] && cmp -s "$w/py.txt" "$tmp/py-tree.txt" && grep -q "^$P/lib/libgrecosim.so.0\$" "$w/pylib.txt"
    check $? "installed Python module: python3 -c \"$pyline\" prints the CLI's header and row: $(tail -1 "$w/py.txt") (library $(cat "$w/pylib.txt"))"
else
    echo "note: no python3 or no installed module: the installed Python module not run"
fi

# ---- uninstall ----
make -s -C "$src" NODEPS=1 BUILD="$build" uninstall DESTDIR="$stage" PREFIX="$prefix" > "$tmp/uninstall.log" 2>&1
left=$(find "$stage" -type f -o -type l | wc -l)
[ "$left" -eq 0 ]; check $? "make uninstall: $left files left under $stage"
[ "$fails" -eq 0 ] || { echo "$fails checks failed"; exit 1; }
exit 0
