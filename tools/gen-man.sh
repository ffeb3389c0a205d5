#!/bin/sh
# gen-man.sh GRECOSIM OUTDIR: the manual pages, generated from the program's own --help at build
# time, so they list every command and flag the build has: OUTDIR/grecosim.1 and one
# OUTDIR/grecosim-COMMAND.1 per command (tests/test_install.sh checks them against --help).
set -e
[ $# -eq 2 ] || { echo "usage: gen-man.sh GRECOSIM OUTDIR" >&2; exit 2; }
bin=$1 out=$2
mkdir -p "$out"
version=$("$bin" --version | awk '{ print $2 }')
main=$("$bin" --help)
cmds=$(printf '%s\n' "$main" | awk '/^commands:/ { on = 1; next } on && /^$/ { exit } on { print $1 }')

# Raw lines: a request line starts with ^A (\001); the rest is text.  Then, on every line:
# backslashes doubled (\e), - as \-, a text line's leading . or ' protected; ^A dropped.
roff() {
    sed 's/\\/\\e/g; s/-/\\-/g' | sed "s/^\\([.']\\)/\\\\\\&\\1/" | sed 's/^\x01//'
}
# OPTIONS of a --help text on stdin ("  --flag ARG  help"; two spaces end the flag)
options() {
    awk '/^options:/ { on = 1; next } on && /^  --/ { sub(/^  /, ""); i = index($0, "  ");
        if (i == 0) { f = $0; h = "" } else { f = substr($0, 1, i - 1); h = substr($0, i); sub(/^ +/, "", h) }
        print "\001.TP"; print "\001.B \"" f "\""; print h }'
}
head() { # NAME TITLE
    printf '\001.TH %s 1 "" "grecosim %s" "grecosim manual"\n\001.SH NAME\n' "$1" "$version"
}

{
    head GRECOSIM
    echo "grecosim - radar cross section by the GRECO method on a model of an early-1990s graphics accelerator"
    printf '\001.SH SYNOPSIS\n\001.B grecosim\nCOMMAND [options]\n\001.SH DESCRIPTION\n'
    printf '%s\n' "$main" | awk '/^commands:/ { exit } NR > 2 && !/^$/'
    printf '\001.SH COMMANDS\n'
    printf '%s\n' "$main" | awk '/^commands:/ { on = 1; next } on && /^$/ { exit }
        on { n = $1; $1 = ""; sub(/^ +/, ""); print "\001.TP"; print "\001.BR grecosim-" n " (1)"; print }'
    printf '\001.SH OPTIONS\n'
    printf '%s\n' "$main" | awk '/^commands:/ { c = 1; next } c && /^$/ { on = 1; next }
        on && /^  --/ { sub(/^  /, ""); i = index($0, " "); print "\001.TP"; print "\001.B " substr($0, 1, i - 1);
                       h = substr($0, i); sub(/^ +/, "", h); print h }'
    printf '\001.SH FILES\n'
    echo "Machine descriptions (--machine NAME), the calibration table and the sample models are looked"
    echo "up in \$GRECOSIM_DATA, then PREFIX/share/grecosim of the installed program or library, then"
    echo "the source tree when the program was built and run there.  The OpenCL kernel is built in;"
    echo "its compiled binaries are cached in \$GS_CL_CACHE, else \$XDG_CACHE_HOME/grecosim, else"
    echo "~/.cache/grecosim."
    printf '\001.SH SEE ALSO\n'
    printf '%s\n' $cmds | awk '{ printf "\001.BR grecosim-%s (1)%s\n", $1, "" }'
} | roff > "$out/grecosim.1"

for c in $cmds; do
    help=$("$bin" "$c" --help)
    brief=$(printf '%s\n' "$main" | awk -v c="$c" '$1 == c { $1 = ""; sub(/^ +/, ""); print; exit }')
    {
        head "GRECOSIM-$(echo "$c" | tr a-z A-Z)"
        echo "grecosim-$c - $brief"
        printf '\001.SH SYNOPSIS\n'
        printf '%s\n' "$help" | awk 'NR == 1 { sub(/^usage: /, ""); print }'
        printf '\001.SH DESCRIPTION\n'
        printf '%s\n' "$help" | awk '/^options:/ { exit } NR > 2 && !/^$/'
        printf '\001.SH OPTIONS\n'
        printf '%s\n' "$help" | options
        printf '\001.SH SEE ALSO\n\001.BR grecosim (1)\n'
    } | roff > "$out/grecosim-$c.1"
done
