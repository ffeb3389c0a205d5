#!/usr/bin/python3
"""Plot grecosim PO and PO + MEC against full-wave points (docs/validation.md).

usage: plot_validation.py OUT.svg TITLE XCOL PO.csv MEC.csv FULLWAVE.csv
  PO.csv, MEC.csv: `grecosim rcs --pol VV,HH` tables (--edges none / mec);
  FULLWAVE.csv: tools/fullwave/openems_rcs.py output (target,freq_hz,theta_deg,phi_deg,pol,rcs_m2,rcs_dbsm);
  XCOL: theta_deg or phi_deg, the swept angle.
"""
import csv
import sys

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path, xcol):
    out = {}
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    if "pol" not in head:  # the full-wave table has no header
        head = ["target", "freq_hz", "theta_deg", "phi_deg", "pol", "rcs_m2", "rcs_dbsm"]
    else:
        rows = rows[1:]
    ix, ip, idb = head.index(xcol), head.index("pol"), head.index("rcs_dbsm")
    for r in rows:
        db = float(r[idb]) if r[idb] != "-inf" else -80.0
        out.setdefault(r[ip], []).append((float(r[ix]), max(db, -80.0)))
    return out


def main(argv):
    if len(argv) != 7:
        sys.stderr.write(__doc__)
        return 2
    out, title, xcol = argv[1], argv[2], argv[3]
    po, mec, fw = load(argv[4], xcol), load(argv[5], xcol), load(argv[6], xcol)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, pol in zip(axes, ("VV", "HH")):
        for data, style, label in ((po, "-", "PO (grecosim)"), (mec, "-", "PO + MEC (grecosim)")):
            if pol in data:
                xs, ys = zip(*sorted(data[pol]))
                ax.plot(xs, ys, style, label=label, linewidth=1.4)
        if pol in fw:
            xs, ys = zip(*sorted(fw[pol]))
            ax.plot(xs, ys, "ko", label="FDTD (openEMS)", markersize=5)
        ax.set_title("%s  %s" % (title, pol))
        ax.set_xlabel(xcol.replace("_deg", " (deg)"))
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("RCS (dBsm)")
    axes[0].legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
