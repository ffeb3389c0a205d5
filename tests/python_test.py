"""test_python: the Python module (src/python/grecosim) against the grecosim command.  Run by
tests/python.sh (build/tests/test_python) with PYTHONPATH and GRECOSIM_LIB set; prints each check
and exits 0, or 1 on a failure."""
import os
import subprocess
import sys
import tempfile

import grecosim

CLI = os.environ["GS_CLI"]
fails = 0
checks = 0


def check(cond, msg):
    global fails, checks
    checks += 1
    print(("ok   " if cond else "FAIL ") + msg)
    if not cond:
        fails += 1


def cli(*args):
    p = subprocess.run([CLI] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    return p.returncode, p.stdout, p.stderr


def cli_rows(*args):
    """The CSV rows without the warnings column."""
    rc, out, _ = cli(*args)
    return rc, [",".join(l.split(",")[:8]) for l in out.splitlines()[1:]]


# the one-liner, in a fresh interpreter
p = subprocess.run([sys.executable, "-c",
                    "import grecosim; print(grecosim.rcs(target='sphere:r=1', freq=3e9, theta=0, phi=0))"],
                   stdout=subprocess.PIPE, universal_newlines=True)
rc, rows = cli_rows("rcs", "--target", "sphere:r=1", "--freq", "3e9", "--theta", "0", "--phi", "0")
lines = p.stdout.splitlines()
check(p.returncode == 0 and rc == 0 and lines[1:] == rows and lines[0] == "theta_deg,phi_deg,freq_hz,pol,rcs_m2,rcs_dbsm,re,im",
      "print(grecosim.rcs(target='sphere:r=1', freq=3e9, theta=0, phi=0)) prints the CLI's row: %s | %s" % (
          lines[1:], rows))

# sweeps, all polarisations, numbers and sweep strings
cases = [
    (dict(target="plate:a=0.3,b=0.3", freq="8GHz:12GHz:2GHz", theta=(0, 60, 30), phi=45, threads=1),
     ["--target", "plate:a=0.3,b=0.3", "--freq", "8GHz:12GHz:2GHz", "--theta", "0:60:30", "--phi", "45", "--threads", "1"]),
    (dict(target="trihedral:a=0.3", freq=5e9, theta="30:60:15", phi=45, threads=2),
     ["--target", "trihedral:a=0.3", "--freq", "5e9", "--theta", "30:60:15", "--phi", "45", "--threads", "2"]),
]
models = os.environ.get("GS_MODELS")
if models:
    cases.append((dict(model=os.path.join(models, "wing.stl"), freq=9.4e9, theta=90, phi="0:180:45", threads=2),
                  ["--model", os.path.join(models, "wing.stl"), "--freq", "9.4e9", "--theta", "90", "--phi", "0:180:45",
                   "--threads", "2"]))
    cases.append((dict(model=grecosim.load_model(os.path.join(models, "wing.igs")), freq=9.4e9, theta=60, phi=30),
                  ["--model", os.path.join(models, "wing.igs"), "--freq", "9.4e9", "--theta", "60", "--phi", "30"]))
for kw, args in cases:
    r = grecosim.rcs(**kw)
    rc, rows = cli_rows("rcs", *args, "--pol", "all")
    got = r.rows(grecosim.POLS)
    same = sum(1 for a, b in zip(got, rows) if a == b)
    check(rc == 0 and len(got) == len(rows) and same == len(rows),
          "rcs(%s): %d of %d rows equal 'grecosim rcs %s --pol all' to the last printed digit" % (
              ", ".join("%s=%r" % kv for kv in kw.items()), same, len(rows), " ".join(args)))
    vv = r.sigma["VV"]
    check(len(vv) == len(r) and all(abs(abs(s) ** 2 - g) <= 1e-15 * max(g, 1e-300) for s, g in zip(r.S["VV"], vv)),
          "sigma['VV'] = |S['VV']|^2 on %d rows" % len(r))

# errors: the library's message, as the CLI prints it
try:
    grecosim.rcs(target="sphere:r=-1", freq=3e9)
    msg = None
except grecosim.Error as e:
    msg = str(e)
rc, out, err = cli("rcs", "--target", "sphere:r=-1", "--freq", "3e9")
check(msg is not None and rc == 2 and err.strip() == "grecosim: " + msg,
      "rcs(target='sphere:r=-1') raises grecosim.Error(%r); the CLI: %r" % (msg, err.strip()))
try:
    grecosim.rcs(target="sphere", freq="0x10")
    msg = None
except grecosim.Error as e:
    msg = str(e)
check(msg is not None and "0x10" in msg, "rcs(freq='0x10') raises: %r" % msg)

# targets
rc, out, _ = cli("targets")
names = [l for l in out.splitlines() if l.isalnum()]
check(list(grecosim.targets()) == names, "targets() = %s (grecosim targets: %s)" % (list(grecosim.targets()), names))

# render: the frame of 'grecosim render --colour x.ppm' (row 0 at the bottom here, at the top in the PPM)
with tempfile.TemporaryDirectory() as tmp:
    ppm = os.path.join(tmp, "c.ppm")
    rc, out, _ = cli("render", "--target", "plate:a=0.3,b=0.3", "--freq", "10e9", "--theta", "30", "--phi", "20",
                     "--colour", ppm)
    f = grecosim.render(target="plate:a=0.3,b=0.3", freq=10e9, theta=30, phi=20)
    with open(ppm, "rb") as fp:
        data = fp.read()
    parts = data.split(b"\n", 3)  # P6, W H, maxval, pixels
    w, h = (int(x) for x in parts[1].split())
    px = parts[3]
    diff = 0
    for y in range(h):
        for x in range(w):
            for c in range(3):
                diff += int(f.colour[h - 1 - y][x][c]) != px[3 * (y * w + x) + c]
    covered = sum(1 for row in f.height_m for v in row if v == v)
    check(rc == 0 and (w, h) == (f.width, f.height) and diff == 0 and covered > 0,
          "render(): %d x %d frame, colour codes equal grecosim render's PPM at every pixel (%d differ), %d covered" % (
              f.width, f.height, diff, covered))

# load_model: the counts of the mesh rcs renders
if models:
    m = grecosim.load_model(os.path.join(models, "wing.obj"))
    rc, out, _ = cli("rcs", "--model", os.path.join(models, "wing.obj"), "--freq", "3e9", "--out",
                     os.path.join(tempfile.gettempdir(), "gs-py-%d.csv" % os.getpid()))
    os.remove(os.path.join(tempfile.gettempdir(), "gs-py-%d.csv" % os.getpid()))
    tris = [l for l in out.splitlines() if "triangles" in l]
    check(rc == 0 and tris and tris[0].endswith("; %d triangles" % len(m.faces)) and
          m.material_names == ["default", "radome", "skin"],
          "load_model(wing.obj): %d vertices, %d triangles, materials %s (rcs: %s)" % (
              len(m.vertices), len(m.faces), m.material_names, tris[0] if tris else "?"))
    mm = grecosim.load_model(os.path.join(models, "wing.stl"), unit="mm")
    m1 = grecosim.load_model(os.path.join(models, "wing.stl"))
    check(len(mm.vertices) == len(m1.vertices) and
      all(a == b / 1000 for va, vb in zip(mm.vertices, m1.vertices) for a, b in zip(va, vb)),
      "load_model(wing.stl, unit='mm'): every coordinate is the file's / 1000 (%d vertices)" % len(mm.vertices))

print("test_python: %d checks, %d failed (numpy: %s)" % (checks, fails, "yes" if grecosim._np is not None else "no, lists"))
sys.exit(1 if fails else 0)
