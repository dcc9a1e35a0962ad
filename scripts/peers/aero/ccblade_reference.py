"""CCBlade (WISDEM 4.2.9) reference numbers for windtrain's aero tests, on the NREL 5 MW deck that
windtrain ships (data/turbines/nrel5mw, from the rosco 2.10.6 wheel), with LINEAR polar
interpolation (CCBlade's own smoothing spline shifts Cp by ~0.007, see reference/bem.md section 4).

Settings: V = 8 m/s, rho = 1.225, pitch 0, precone = tilt = shear = 0, 3 blades, tip loss on,
hub loss off, drag in the induction, wake rotation; AeroDyn hub and tip nodes dropped (17 stations).

Run:  python3 -m venv /tmp/v && /tmp/v/bin/pip install numpy scipy && /tmp/v/bin/pip install --no-deps wisdem==4.2.9
      /tmp/v/bin/python scripts/peers/aero/ccblade_reference.py    (writes ccblade_reference.json here)
"""
import json, os, sys, time, types
import numpy as np

# import wisdem.ccblade without wisdem/__init__.py (which pulls OpenMDAO etc.)
sp = [p for p in sys.path if p.endswith("site-packages")][0]
pkg = types.ModuleType("wisdem"); pkg.__path__ = [os.path.join(sp, "wisdem")]; sys.modules["wisdem"] = pkg
from wisdem.ccblade.ccblade import CCBlade  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DECK = os.path.join(HERE, "..", "..", "..", "data", "turbines", "nrel5mw")


def polar(path):
    lines = open(path).read().splitlines()
    k = [i for i, l in enumerate(lines) if "NumAlf" in l and not l.strip().startswith("!")][0]
    n = int(lines[k].split()[0]); rows = []
    for l in lines[k + 1:]:
        t = l.strip()
        if not t or t.startswith("!"):
            continue
        rows.append([float(x) for x in t.split()[:3]])
        if len(rows) == n:
            break
    return np.array(rows)


def blade(path):
    lines = open(path).read().splitlines()
    k = [i for i, l in enumerate(lines) if "NumBlNds" in l][0]
    n = int(lines[k].split()[0]); rows = []
    for l in lines[k + 3:]:
        t = l.strip()
        if not t or t.startswith("!"):
            continue
        rows.append([float(x) for x in t.split()[:7]])
        if len(rows) == n:
            break
    return np.array(rows)


class LinAF:
    """Linear interpolation in alpha (no Reynolds dependence), CCBlade's airfoil interface."""
    def __init__(s, p): s.a = np.deg2rad(p[:, 0]); s.cl = p[:, 1]; s.cd = p[:, 2]
    def evaluate(s, alpha, Re, return_cm=False):
        cl, cd = np.interp(alpha, s.a, s.cl), np.interp(alpha, s.a, s.cd)
        return (cl, cd, 0.0) if return_cm else (cl, cd)
    def derivatives(s, alpha, Re):
        h = 1e-6; c1, d1 = s.evaluate(alpha + h, Re); c0, d0 = s.evaluate(alpha - h, Re)
        return (c1 - c0) / 2 / h, 0.0, (d1 - d0) / 2 / h, 0.0


afnames = ["Cylinder1", "Cylinder2", "DU40_A17", "DU35_A17", "DU30_A17", "DU25_A17", "DU21_A17", "NACA64_A17"]
afs = [LinAF(polar(os.path.join(DECK, "Airfoils", n + ".dat"))) for n in afnames]
b = blade(os.path.join(DECK, "NRELOffshrBsline5MW_AeroDyn_blade.dat"))
Rhub, Rtip = 1.5, 63.0
r = Rhub + b[:, 0]
keep = (r > Rhub + 1e-9) & (r < Rtip - 1e-3)
rot = CCBlade(r[keep], b[keep, 5], b[keep, 4], [afs[int(i) - 1] for i in b[keep, 6]], Rhub, Rtip,
              B=3, rho=1.225, mu=1.81e-5, precone=0.0, tilt=0.0, yaw=0.0, shearExp=0.0, hubHt=90.0,
              nSector=1, tiploss=True, hubloss=False, wakerotation=True, usecd=True)
V = 8.0
tsrs = np.array([3, 4, 5, 6, 7, 7.5, 8, 9, 10, 11.0])
rpm = tsrs * V / Rtip * 60 / (2 * np.pi)
out, _ = rot.evaluate(np.full(len(tsrs), V), rpm, np.zeros(len(tsrs)), coefficients=True)
t0 = time.perf_counter(); n = 20
for _ in range(n):
    rot.evaluate([V], [rpm[5]], [0.0], coefficients=True)
dt = (time.perf_counter() - t0) / n
res = {"settings": "NREL 5MW (rosco deck), V 8 m/s, rho 1.225, pitch 0, tip loss on, hub loss off, "
                   "linear polars, no precone/tilt/shear, WISDEM 4.2.9 CCBlade",
       "tsr": tsrs.tolist(), "cp": [round(float(x), 6) for x in out["CP"]],
       "ct": [round(float(x), 6) for x in out["CT"]], "cq": [round(float(x), 6) for x in out["CQ"]],
       "seconds_per_point_python_linear_polars": dt}
json.dump(res, open(os.path.join(HERE, "ccblade_reference.json"), "w"), indent=1)
for t, cp, ct in zip(tsrs, out["CP"], out["CT"]):
    print(f"TSR {t:5.2f}: CP {cp:.4f} CT {ct:.4f}")
print(f"{dt*1e3:.2f} ms per point (CCBlade with python-level linear polars)")
