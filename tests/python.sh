#!/bin/sh
# test_python: tests/python_test.py (the Python module against the grecosim command) when python3
# is here; skipped otherwise, and in a sanitizer build (an instrumented libgrecosim.so cannot be
# loaded into python).  Copied to BUILD/tests/test_python by the Makefile (@SRC@, @SANITIZE@).
src='@SRC@'
build=${GS_BUILD:-build}
case $build in /*) ;; *) build=$src/$build ;; esac
[ -z '@SANITIZE@' ] || { echo "skip: sanitizer build (libgrecosim.so instrumented)"; exit 77; }
py=$(command -v python3) || { echo "skip: no python3"; exit 77; }
GRECOSIM_LIB="$build/libgrecosim.so.0" PYTHONPATH="$src/src/python" GS_CLI="$build/grecosim" GS_MODELS="$build/models" \
    "$py" "$src/tests/python_test.py"
