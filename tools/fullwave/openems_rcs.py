#!/usr/bin/python3
"""Monostatic RCS of a PEC target by FDTD (openEMS, Debian's python3-openems), for
docs/validation.md: a plane wave from the radar direction (theta, phi) with E along theta-hat (VV)
or phi-hat (HH), a near-to-far-field box in the scattered-field region, and
sigma_pp = 4 pi R^2 |E_p(theta, phi)|^2 / |E_0|^2 from the far field at R = 1 m, both taken at
FREQ from a Gaussian pulse (FREQ +- FREQ/2): E_p as openEMS's nf2ff transforms it, E_0 the same
single-sided transform of the excitation signal.  Cells lambda/20 at 1.5 FREQ (the almond: at
most 3 mm), PML 8 cells.

Targets: a square plate (zero thickness, in z = 0, on grid lines) or the NASA almond (EMCC
formula, REFERENCES section 4, as a polyhedron).  Not part of `make test`; needs
`apt-get install openems python3-openems` and minutes of CPU per aspect.

usage: openems_rcs.py plate A_M FREQ_HZ THETA_DEG[,..] PHI_DEG POL [THREADS]
       openems_rcs.py empty A_M FREQ_HZ THETA_DEG[,..] PHI_DEG POL [THREADS]   (the plate's box
              without the plate: the floor the total-field/scattered-field boundary leaves)
       openems_rcs.py almond FREQ_HZ THETA_DEG PHI_DEG[,..] POL [THREADS]
prints: target,freq_hz,theta_deg,phi_deg,pol,rcs_m2,rcs_dbsm
"""
import math
import os
import shutil
import sys
import tempfile

import numpy as np
from CSXCAD import ContinuousStructure
from openEMS import openEMS

C0 = 299792458.0


def grid_lines(lo, hi, step, fixed):
    """Uniform lines from lo to hi at about step, through every value of fixed."""
    pts = sorted(set([lo, hi] + list(fixed)))
    out = []
    for a, b in zip(pts[:-1], pts[1:]):
        n = max(1, int(math.ceil((b - a) / step)))
        out.extend(a + (b - a) * i / n for i in range(n))
    out.append(pts[-1])
    return np.array(out)


def almond_mesh(d, nt=60, npsi=48):
    """Vertices and triangles of the EMCC almond (tip at +x)."""
    ts = [-0.416667 + (0.416667 + 0.583333) * i / nt for i in range(nt + 1)]
    rings = []
    for t in ts:
        if t < 0:
            f = math.sqrt(max(0.0, 1 - (t / 0.416667) ** 2))
            yr, zr = 0.193333 * d * f, 0.064444 * d * f
        else:
            f = math.sqrt(max(0.0, 1 - (t / 2.08335) ** 2)) - 0.96
            yr, zr = 4.83345 * d * f, 1.61115 * d * f
        rings.append((d * t, max(yr, 0.0), max(zr, 0.0)))
    verts, tris = [], []
    verts.append([rings[0][0], 0, 0])
    for x, yr, zr in rings[1:-1]:
        for j in range(npsi):
            p = -math.pi + 2 * math.pi * j / npsi
            verts.append([x, yr * math.cos(p), zr * math.sin(p)])
    verts.append([rings[-1][0], 0, 0])
    nr = len(rings) - 2
    for j in range(npsi):
        tris.append([0, 1 + (j + 1) % npsi, 1 + j])
    for i in range(nr - 1):
        for j in range(npsi):
            a, b = 1 + i * npsi + j, 1 + i * npsi + (j + 1) % npsi
            c, e = a + npsi, b + npsi
            tris += [[a, b, e], [a, e, c]]
    last = len(verts) - 1
    for j in range(npsi):
        tris.append([last, 1 + (nr - 1) * npsi + j, 1 + (nr - 1) * npsi + (j + 1) % npsi])
    return verts, tris


def run(target, size_m, freq, theta_deg, phi_deg, pol, threads):
    th, ph = math.radians(theta_deg), math.radians(phi_deg)
    lam_min = C0 / (1.5 * freq)
    cell = lam_min / 20.0
    r = np.array([math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)])
    vth = np.array([math.cos(th) * math.cos(ph), math.cos(th) * math.sin(ph), -math.sin(th)])
    vph = np.array([-math.sin(ph), math.cos(ph), 0.0])
    e_dir = vth if pol == "VV" else vph

    fdtd = openEMS(EndCriteria=1e-4, NrTS=60000)
    fdtd.SetGaussExcite(freq, 0.5 * freq)
    fdtd.SetBoundaryCond(["PML_8"] * 6)
    csx = ContinuousStructure()
    fdtd.SetCSX(csx)
    mesh = csx.GetGrid()
    mesh.SetDeltaUnit(1.0)
    metal = csx.AddMetal("target")
    if target in ("plate", "empty"):
        h = size_m / 2
        ext = [h, h, 0.0]
        if target == "plate":
            metal.AddBox([-h, -h, 0.0], [h, h, 0.0], priority=10)
        fixed = [[-h, h], [-h, h], [0.0]]
    else:
        verts, tris = almond_mesh(size_m)
        poly = metal.AddPolyhedron(priority=10)
        for v in verts:
            poly.AddVertex(*v)
        for t in tris:
            poly.AddFace(t)
        v = np.array(verts)
        ext = [float(np.max(np.abs(v[:, k]))) for k in range(3)]
        fixed = [[], [], []]
    if target != "almond":
        # half a wavelength of air around the target; the total-field box a quarter wavelength out
        pad = 0.5 * C0 / freq + 6 * cell
        tf = [e + 0.25 * C0 / freq for e in ext]
    else:
        # the almond is thin (33 mm): cells of at most 3 mm, the total-field box 4 cells out, then
        # 8 cells for the recording box and 8 of PML
        cell = min(cell, 0.003)
        tf = [e + 4 * cell for e in ext]
        pad = 20 * cell
    for k, name in enumerate("xyz"):
        lo, hi = -ext[k] - pad, ext[k] + pad
        mesh.SetLines(name, grid_lines(lo, hi, cell, fixed[k]))
    # the nf2ff box (CreateNF2FFBox: inside the PML) lies outside the total-field box
    exc = csx.AddExcitation("plane_wave", exc_type=10, exc_val=list(e_dir))
    exc.SetPropagationDir(list(-r))
    exc.SetFrequency(freq)
    exc.AddBox([-tf[0], -tf[1], -tf[2]], [tf[0], tf[1], tf[2]])
    nf2ff = fdtd.CreateNF2FFBox()
    path = os.environ.get("GS_OPENEMS_KEEP") or tempfile.mkdtemp(prefix="gs_openems_")
    try:
        fdtd.Run(path, cleanup=True, verbose=0, numThreads=threads)
        res = nf2ff.CalcNF2FF(path, [freq], [theta_deg], [phi_deg], radius=1.0)
        e_far = res.E_theta[0][0][0] if pol == "VV" else res.E_phi[0][0][0]
        # the far field is the single-sided DFT (2 sum x e^{-j w t} dt, openEMS's convention) of the
        # recorded fields: divide by the same transform of the incident wave's signal
        et = np.loadtxt(os.path.join(path, "et"))
        dt = et[1, 0] - et[0, 0]
        e_inc = 2.0 * np.sum(et[:, 1] * np.exp(-2j * math.pi * freq * et[:, 0])) * dt
        if os.environ.get("GS_OPENEMS_DEBUG"):
            sys.stderr.write("nf2ff box %s..%s, tf box %s, Prad %s\n" % (nf2ff.start, nf2ff.stop, tf, res.Prad))
    finally:
        if not os.environ.get("GS_OPENEMS_KEEP"):
            shutil.rmtree(path, ignore_errors=True)
    return 4 * math.pi * abs(e_far) ** 2 / (abs(e_inc) ** 2 * float(np.dot(e_dir, e_dir)))


def main(argv):
    if len(argv) < 6:
        sys.stderr.write(__doc__)
        return 2
    target = argv[1]
    threads = int(argv[7]) if len(argv) > 7 else 2
    if target in ("plate", "empty"):
        size, freq, thetas, phis, pol = float(argv[2]), float(argv[3]), argv[4], argv[5], argv[6]
    elif target == "almond":
        size, freq, thetas, phis, pol = 0.252374, float(argv[2]), argv[3], argv[4], argv[5]
        threads = int(argv[6]) if len(argv) > 6 else 2
    else:
        sys.stderr.write("openems_rcs.py: unknown target '%s' (plate, empty or almond)\n" % target)
        return 2
    ts, ps = [float(x) for x in thetas.split(",")], [float(x) for x in phis.split(",")]
    if len(ts) * len(ps) > 1:
        # one simulation per process: openEMS's Python objects do not survive a second run
        import subprocess
        rc = 0
        for t in ts:
            for p in ps:
                args = [sys.executable, argv[0], target] + ([str(size)] if target != "almond" else [])
                args += [str(freq), repr(t), repr(p), pol, str(threads)]
                out = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
                rc |= out.returncode
                sys.stdout.write("".join(l + "\n" for l in out.stdout.splitlines() if l.startswith(target + ",")))
                sys.stdout.flush()
        return rc
    s = run(target, size, freq, ts[0], ps[0], pol, threads)
    print("%s,%.6g,%g,%g,%s,%.6g,%.3f" % (target, freq, ts[0], ps[0], pol, s, 10 * math.log10(s) if s > 0 else -999))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
