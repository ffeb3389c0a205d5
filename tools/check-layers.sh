#!/bin/sh
# Layer check (docs/architecture.md, "Layers"): from the object files of a build, with nm, that no
# object refers to a symbol defined in a folder its layer may not use.  `make test` runs it as
# BUILD/tests/test_layers (a copy of this file).
#
# Usage: tools/check-layers.sh [BUILD]     BUILD: the build folder (default $GS_BUILD, else the
#        folder this copy sits two levels down in, else build); its objects are BUILD/obj/**/*.o.
# Prints every rule with the objects and references it compared; on a failure, each offending
# object and symbol and where that symbol is defined.  Exit 0 pass, 1 fail.
#
# The rules: one a line, three fields separated by white space.
#   from    objects whose path (under BUILD/obj) begins with this
#   uses    may not refer to symbols defined in objects whose path begins with one of these
#           (comma-separated; * is any object of ours)
#   except  ... unless it also begins with one of these (comma-separated; - for none)
# A new rule is one line here.
RULES='
# from         uses            except
hw/            src/            src/util/
src/util/      *               src/util/
src/optim/     *               src/util/,src/optim/
src/greco/     src/render/fast.o,src/render/sim_render.o,src/render/osmesa.o,src/render/idpass.o,src/render/driver.o,src/render/workload.o,src/run/,src/cli/   -
src/radar/     *               src/util/
'
# (src/radar: range profiles and ISAR images are formed from the samples they are given, with
# the utilities alone.)
# (src/optim: the methods see a problem only through its evaluation callback; the RCS problem that
# gives it is src/run/optimise.c.)
# (src/greco: the GRECO aspect pipeline is given its frames; it calls no renderer (the fast, the
# cycle-level and the OSMesa ones, the ID pass, the host driver) and nothing of the run layer or
# the CLI above it.  It does use src/render/view.o, the radar's view: depth code -> height and
# pixel -> screen position, the geometry the frames are decoded with.)

here=$(cd "$(dirname "$0")" && pwd)
if [ -n "$1" ]; then
    build=$1
elif [ -n "$GS_BUILD" ]; then
    build=$GS_BUILD
elif [ -d "$here/../obj" ]; then
    build=$here/..
else
    build=build
fi
obj=$build/obj
if [ ! -d "$obj" ]; then
    echo "check-layers: $obj: no object folder (build first)"
    exit 1
fi
command -v nm >/dev/null 2>&1 || { echo "check-layers: nm not found"; exit 1; }

tmp=$(mktemp) || exit 1
trap 'rm -f "$tmp"' EXIT INT TERM

# One line per symbol: "D SYMBOL OBJECT" for a global definition, "U SYMBOL OBJECT" for a reference.
# Objects whose source is gone (a file moved or removed since that build) are left out when run
# from the source tree.
top=$(pwd)
[ -f "$top/Makefile" ] && [ -d "$top/src" ] || top=
(cd "$obj" && find . -name '*.o' | sed 's|^\./||' | LC_ALL=C sort) | while read -r o; do
    [ -z "$top" ] || [ -f "$top/${o%.o}.c" ] || continue
    nm -g --defined-only "$obj/$o" 2>/dev/null | awk -v o="$o" 'NF >= 3 { print "D", $3, o }'
    nm -u "$obj/$o" 2>/dev/null | awk -v o="$o" 'NF >= 2 { print "U", $2, o }'
done >"$tmp"
if ! grep -q '^D ' "$tmp"; then
    echo "check-layers: no symbols defined in $obj"
    exit 1
fi

printf '%s\n' "$RULES" | awk -v listing="$tmp" -v obj="$obj" '
function starts(s, list,    n, a, i) {
    if (list == "-") return 0
    n = split(list, a, ",")
    for (i = 1; i <= n; i++)
        if (a[i] == "*" || index(s, a[i]) == 1) return 1
    return 0
}
BEGIN {
    while ((getline line < listing) > 0) {
        split(line, f, " ")
        if (f[1] == "D") {
            if (!(f[2] in owner)) owner[f[2]] = f[3]
            objs[f[3]] = 1
        } else {
            nref++
            rsym[nref] = f[2]; robj[nref] = f[3]
            objs[f[3]] = 1
        }
    }
    close(listing)
    nobj = 0
    for (o in objs) nobj++
    printf "check-layers: %d objects under %s\n", nobj, obj
}
/^[ \t]*(#|$)/ { next }
{
    from = $1; uses = $2; except = ($3 == "" ? "-" : $3)
    nrules++
    n = 0; checked = 0; bad = 0
    for (o in objs) if (index(o, from) == 1) n++
    for (r = 1; r <= nref; r++) {
        o = robj[r]
        if (index(o, from) != 1 || !(rsym[r] in owner)) continue
        checked++
        d = owner[rsym[r]]
        if (starts(d, uses) && !starts(d, except)) {
            printf "FAIL %s refers to %s, defined in %s (%s may not use %s%s)\n", o, rsym[r], d, from, uses,
                   except == "-" ? "" : " outside " except
            bad++
        }
    }
    printf "%s %s may not use %s%s: %d objects, %d references to our symbols compared, %d offending\n",
           bad ? "FAIL" : "ok  ", from, uses, except == "-" ? "" : " outside " except, n, checked, bad
    if (n == 0) { printf "FAIL rule %s: no object matches\n", from; bad++ }
    nbad += bad
}
END {
    printf "check-layers: %d rules, %s\n", nrules, nbad ? nbad " failures" : "all hold"
    exit nbad ? 1 : 0
}'
