"""docs/python.md's worked example: the wing's RCS over azimuth at 9.4 GHz, VV and HH, plotted
with matplotlib (to wing_cut.png), and the same cut written as CSV.

    PYTHONPATH=src/python python3 docs/examples/plot_cut.py build/models/wing.stl
"""
import sys

import grecosim

model = sys.argv[1] if len(sys.argv) > 1 else "build/models/wing.stl"
cut = grecosim.rcs(model=model, freq="9.4GHz", theta=90, phi=(0, 180, 1))
print("%d aspects; VV peak %.2f dBsm at phi %g deg" % (
    len(cut), max(cut.dbsm["VV"]), cut.phi_deg[list(cut.dbsm["VV"]).index(max(cut.dbsm["VV"]))]))
with open("wing_cut.csv", "w") as f:  # the rows `grecosim rcs --pol VV,HH` would print
    f.write("\n".join(["theta_deg,phi_deg,freq_hz,pol,rcs_m2,rcs_dbsm,re,im"] + cut.rows(("VV", "HH"))) + "\n")
try:
    import matplotlib
    matplotlib.use("Agg")  # no display needed
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: wrote wing_cut.csv only")
    sys.exit(0)
fig, ax = plt.subplots(figsize=(7, 4))
for pol in ("VV", "HH"):
    ax.plot(cut.phi_deg, cut.dbsm[pol], label=pol)
ax.set_xlabel("phi (deg)")
ax.set_ylabel("RCS (dBsm)")
ax.set_title("wing.stl, theta 90 deg, 9.4 GHz (grecosim)")
ax.grid(True)
ax.legend()
fig.savefig("wing_cut.png", dpi=100)
print("wrote wing_cut.png and wing_cut.csv")
