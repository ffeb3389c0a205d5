#!/bin/sh
# Install grecosim's optional Debian packages when possible (root or sudo, apt-get available);
# otherwise say what to install and carry on.  Never fails the build: everything installed here
# is optional, and what needs a missing library is left out (its tests are skipped).
# libpng: PNG images; OSMesa: the OpenGL reference renderer; OpenEXR: float images (OpenEXRCore);
# GLFW + GL + Xvfb: the preview window and its tests without a display; Embree: the ray tracer of
# the multiple reflections (the own BVH is used without it); FFTW: the ISAR and range-profile
# transforms; HDF5 (+ h5dump): signature databases; Open MPI: sweeps across ranks; NLopt: the
# optimiser's library methods; numpy: the Python module's arrays and the facet-sum baseline.
# Not installed here (not needed by the build or `make test`): openems python3-openems, the FDTD
# solver of the full-wave validation runs in docs/validation.md (tools/fullwave/).
PKGS="pkg-config libpng-dev libosmesa6-dev libopenexr-dev libglfw3-dev libgl-dev libgl1-mesa-dri xvfb xauth ocl-icd-opencl-dev opencl-headers pocl-opencl-icd libembree-dev libfftw3-dev libhdf5-dev hdf5-tools libopenmpi-dev openmpi-bin libnlopt-dev python3-numpy"

missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0

if ! command -v apt-get >/dev/null 2>&1; then
    echo "install-deps: apt-get not found; install these packages yourself:$missing" >&2
    exit 0
fi
if [ "$(id -u)" = 0 ]; then
    SUDO=""
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    SUDO="sudo -n"
else
    echo "install-deps: not root and no sudo; to get every feature install:$missing" >&2
    exit 0
fi
echo "install-deps: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get install -y -q --no-install-recommends $missing >/dev/null 2>&1; then
    $SUDO apt-get update -q >/dev/null 2>&1
    $SUDO apt-get install -y -q --no-install-recommends $missing >/dev/null 2>&1 ||
        echo "install-deps: could not install$missing; building without them" >&2
fi
exit 0
