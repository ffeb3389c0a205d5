"""grecosim from Python: ctypes over libgrecosim.so (docs/python.md).

    import grecosim
    r = grecosim.rcs(target='sphere:r=1', freq=3e9, theta=0, phi=0)
    print(r)                 # the rows as `grecosim rcs` prints them
    r.S['VV'], r.sigma['VV'] # arrays (numpy when it is installed, lists otherwise)

rcs() runs the library's job with the rcs command's defaults (gs_rcs_job_init, gs_rcs_run), so
its numbers equal the command's for the same target, sweeps and threads.  Errors raise
grecosim.Error with the library's message.
"""
import ctypes
import ctypes.util
import math
import os

try:
    import numpy as _np
except ImportError:  # lists instead
    _np = None

__all__ = ["Error", "rcs", "render", "targets", "load_model", "RCS", "Frame", "Model", "library_path"]

POLS = ("VV", "HH", "HV", "VH")  # the order of gs_pol
_COLS = 19                       # GS_SIMPLE_RCS_COLS
_ERR_MAX = 512                   # GS_ERR_MSG_MAX


class Error(Exception):
    """A grecosim error: the library's one-line message."""


def _find_library():
    """GRECOSIM_LIB, then the install prefix of this package (PREFIX/lib/pythonX.Y/site-packages/
    grecosim -> PREFIX/lib), then the source tree's build/, then the loader's search path."""
    env = os.environ.get("GRECOSIM_LIB")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    for rel in (("..", "..", ".."), ("..", "..", "..", "build")):
        cand = os.path.normpath(os.path.join(here, *rel, "libgrecosim.so.0"))
        if os.path.exists(cand):
            return cand
    found = ctypes.util.find_library("grecosim")
    if found:
        return found
    raise Error("libgrecosim.so not found (set GRECOSIM_LIB, or make install the library)")


library_path = _find_library()
_lib = ctypes.CDLL(library_path)

_c_double_p = ctypes.POINTER(ctypes.c_double)
_lib.gs_simple_rcs.argtypes = [ctypes.c_char_p] * 6 + [ctypes.c_int, ctypes.POINTER(_c_double_p),
                                                        ctypes.POINTER(ctypes.c_size_t), ctypes.c_char_p]
_lib.gs_simple_rcs.restype = ctypes.c_int
_lib.gs_simple_render.argtypes = [ctypes.c_char_p] * 3 + [ctypes.c_double] * 3 + [
    ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_int),
    ctypes.POINTER(ctypes.POINTER(ctypes.c_uint16)), ctypes.POINTER(ctypes.POINTER(ctypes.c_uint32)),
    ctypes.POINTER(_c_double_p), ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int),
    ctypes.POINTER(ctypes.c_int), ctypes.c_char_p]
_lib.gs_simple_render.restype = ctypes.c_int
_lib.gs_simple_target_name.argtypes = [ctypes.c_size_t]
_lib.gs_simple_target_name.restype = ctypes.c_char_p
_lib.gs_simple_target_help.argtypes = [ctypes.c_size_t]
_lib.gs_simple_target_help.restype = ctypes.c_char_p
_lib.gs_simple_load_model.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.POINTER(_c_double_p),
                                      ctypes.POINTER(ctypes.c_size_t),
                                      ctypes.POINTER(ctypes.POINTER(ctypes.c_uint32)),
                                      ctypes.POINTER(ctypes.POINTER(ctypes.c_uint16)),
                                      ctypes.POINTER(ctypes.c_size_t),
                                      ctypes.POINTER(ctypes.POINTER(ctypes.c_char_p)),
                                      ctypes.POINTER(ctypes.c_size_t), ctypes.c_char_p]
_lib.gs_simple_load_model.restype = ctypes.c_int
_lib.gs_simple_free.argtypes = [ctypes.c_void_p]
_lib.gs_simple_free.restype = None
_lib.gs_simple_free_names.argtypes = [ctypes.POINTER(ctypes.c_char_p), ctypes.c_size_t]
_lib.gs_simple_free_names.restype = None


def _b(s):
    return None if s is None else str(s).encode()


def _sweep(x):
    """A number (the shortest repr that reads back to the same double), a (start, stop, step)
    tuple, or a string as the command line takes it ('0:90:1', '9.92GHz')."""
    if x is None or isinstance(x, str):
        return _b(x)
    if isinstance(x, (tuple, list)):
        return ":".join(repr(float(v)) for v in x).encode()
    return repr(float(x)).encode()


def _array(values, typecode=None):
    if _np is not None:
        return _np.array(values, dtype=typecode) if typecode else _np.array(values)
    return list(values)


def _check(st, err):
    if st != 0:
        raise Error(err.value.decode(errors="replace") or "grecosim: error %d" % st)


def _model_path(model):
    return model.path if isinstance(model, Model) else model


class RCS:
    """Rows theta-major, then phi, then frequency: theta_deg, phi_deg, freq_hz (arrays), and per
    polarisation ('VV', 'HH', 'HV', 'VH') S[p] (complex scattering amplitude, m), sigma[p] (m^2)
    and dbsm[p] (-inf for 0)."""

    def __init__(self, table):
        self._table = table
        col = lambda k: [r[k] for r in table]
        self.theta_deg = _array(col(0))
        self.phi_deg = _array(col(1))
        self.freq_hz = _array(col(2))
        self.S, self.sigma, self.dbsm = {}, {}, {}
        for p, name in enumerate(POLS):
            self.S[name] = _array([complex(r[3 + 4 * p], r[4 + 4 * p]) for r in table])
            self.sigma[name] = _array(col(5 + 4 * p))
            self.dbsm[name] = _array(col(6 + 4 * p))

    def __len__(self):
        return len(self._table)

    def rows(self, pols=("VV",)):
        """The CSV rows of `grecosim rcs --pol ...`, formatted as the command formats them
        (without the warnings column)."""
        out = []
        for r in self._table:
            f = r[2]
            fq = "%.0f" % f if f == math.floor(f) and abs(f) < 1e15 else "%.3f" % f
            for name in pols:
                p = POLS.index(name)
                sig, db = r[5 + 4 * p], r[6 + 4 * p]
                out.append("%.10g,%.10g,%s,%s,%.10e,%s,%.10e,%.10e" % (
                    r[0], r[1], fq, name, sig, "%.4f" % db if sig > 0 else "", r[3 + 4 * p], r[4 + 4 * p]))
        return out

    def __repr__(self):
        return "\n".join(["theta_deg,phi_deg,freq_hz,pol,rcs_m2,rcs_dbsm,re,im"] + self.rows())


def rcs(target=None, model=None, freq=None, theta=0, phi=0, unit=None, threads=0):
    """RCS with the rcs command's default chain.  target: a built-in spec ('sphere:r=1'), or
    model: a file path (.stl, .obj with unit 'm', 'cm', 'mm', 'in', 'ft'; .igs) or a Model.
    freq, theta, phi: a number, (start, stop, step) or a sweep string.  threads 0: the cores
    (the rows are the same for any number)."""
    err = ctypes.create_string_buffer(_ERR_MAX)
    rows = _c_double_p()
    n = ctypes.c_size_t()
    st = _lib.gs_simple_rcs(_b(target), _b(_model_path(model)), _b(unit), _sweep(freq), _sweep(theta), _sweep(phi),
                            int(threads), ctypes.byref(rows), ctypes.byref(n), err)
    try:
        _check(st, err)
        table = [tuple(rows[i * _COLS + k] for k in range(_COLS)) for i in range(n.value)]
    finally:
        _lib.gs_simple_free(rows)
    return RCS(table)


class Frame:
    """One frame as rcs sums it: colour (height x width x 3 colour codes: the encoded normal),
    depth (height x width depth codes), height_m (height toward the radar, NaN uncovered), row 0 at
    the bottom; pixel_m, z_bits, colour_bits."""

    def __init__(self, w, h, rgb, z, hm, pixel_m, z_bits, colour_bits):
        self.width, self.height, self.pixel_m, self.z_bits, self.colour_bits = w, h, pixel_m, z_bits, colour_bits
        if _np is not None:
            self.colour = _np.ctypeslib.as_array(rgb, shape=(h * w * 3,)).astype(_np.uint16).reshape(h, w, 3)
            self.depth = _np.ctypeslib.as_array(z, shape=(h * w,)).astype(_np.uint32).reshape(h, w)
            self.height_m = _np.ctypeslib.as_array(hm, shape=(h * w,)).copy().reshape(h, w)
        else:
            self.colour = [[tuple(rgb[3 * (y * w + x) + c] for c in range(3)) for x in range(w)] for y in range(h)]
            self.depth = [[z[y * w + x] for x in range(w)] for y in range(h)]
            self.height_m = [[hm[y * w + x] for x in range(w)] for y in range(h)]

    def __repr__(self):
        return "grecosim.Frame(%d x %d pixels of %.6g m, %d-bit z, %d-bit colour)" % (
            self.width, self.height, self.pixel_m, self.z_bits, self.colour_bits)


def render(target=None, model=None, freq=None, theta=0.0, phi=0.0, unit=None):
    """The frame the rcs command sums at one aspect (its view fit for freq)."""
    err = ctypes.create_string_buffer(_ERR_MAX)
    w, h, zb, cb = ctypes.c_int(), ctypes.c_int(), ctypes.c_int(), ctypes.c_int()
    rgb, z, hm = ctypes.POINTER(ctypes.c_uint16)(), ctypes.POINTER(ctypes.c_uint32)(), _c_double_p()
    pm = ctypes.c_double()
    if freq is None:
        raise Error("render: freq is required (Hz)")
    st = _lib.gs_simple_render(_b(target), _b(_model_path(model)), _b(unit), float(freq), float(theta), float(phi),
                               ctypes.byref(w), ctypes.byref(h), ctypes.byref(rgb), ctypes.byref(z), ctypes.byref(hm),
                               ctypes.byref(pm), ctypes.byref(zb), ctypes.byref(cb), err)
    try:
        _check(st, err)
        return Frame(w.value, h.value, rgb, z, hm, pm.value, zb.value, cb.value)
    finally:
        for p in (rgb, z, hm):
            _lib.gs_simple_free(p)


def targets():
    """The built-in targets: a dict of name -> one-line description."""
    out, i = {}, 0
    while True:
        name = _lib.gs_simple_target_name(i)
        if name is None:
            return out
        out[name.decode()] = _lib.gs_simple_target_help(i).decode()
        i += 1


class Model:
    """A model file as rcs reads it: vertices (n x 3, metres), faces (m x 3 vertex indices),
    materials (m material ids) and material_names; pass it to rcs(model=...)."""

    def __init__(self, path, unit, vertices, faces, materials, names):
        self.path, self.unit = path, unit
        self.vertices, self.faces, self.materials, self.material_names = vertices, faces, materials, names

    def __repr__(self):
        return "grecosim.Model(%r: %d vertices, %d triangles, materials %s)" % (
            self.path, len(self.vertices), len(self.faces), self.material_names)


def load_model(path, unit=None):
    """Read an STL, OBJ or IGES (tessellated) model."""
    err = ctypes.create_string_buffer(_ERR_MAX)
    pos, tri, mat = _c_double_p(), ctypes.POINTER(ctypes.c_uint32)(), ctypes.POINTER(ctypes.c_uint16)()
    names = ctypes.POINTER(ctypes.c_char_p)()
    nv, nf, nm = ctypes.c_size_t(), ctypes.c_size_t(), ctypes.c_size_t()
    st = _lib.gs_simple_load_model(_b(path), _b(unit), ctypes.byref(pos), ctypes.byref(nv), ctypes.byref(tri),
                                   ctypes.byref(mat), ctypes.byref(nf), ctypes.byref(names), ctypes.byref(nm), err)
    try:
        _check(st, err)
        verts = _array([[pos[3 * i + k] for k in range(3)] for i in range(nv.value)])
        faces = _array([[tri[3 * i + k] for k in range(3)] for i in range(nf.value)])
        mats = _array([mat[i] for i in range(nf.value)])
        mnames = [names[i].decode() for i in range(nm.value)]
    finally:
        _lib.gs_simple_free(pos)
        _lib.gs_simple_free(tri)
        _lib.gs_simple_free(mat)
        _lib.gs_simple_free_names(names, nm.value)
    return Model(str(path), unit, verts, faces, mats, mnames)
