"""CCBlade (WISDEM 4.2.9) on windtrain's reconstructed "paper" rotor, as an independent check of
the turbine the study runs: same blade (chord, twist, polar per element, exported by
`windtrain rotor --turbine paper --elements --format json`), same NeuralFoil+Viterna polars
(data/turbines/paper/*.csv) with LINEAR interpolation, R = 38.75 m, hub 1.5 m, 3 blades,
rho 1.225, 11 rpm, pitch 0, tip AND hub loss on (windtrain's defaults), no tilt/cone/shear.

Run:  windtrain rotor --turbine paper --elements --format json > /tmp/paper_blade.json
      python scripts/peers/aero/ccblade_paper.py /tmp/paper_blade.json   (writes ccblade_paper.json)
"""
import json, os, sys, types
import numpy as np

sp = [p for p in sys.path if p.endswith("site-packages")][0]
pkg = types.ModuleType("wisdem"); pkg.__path__ = [os.path.join(sp, "wisdem")]; sys.modules["wisdem"] = pkg
from wisdem.ccblade.ccblade import CCBlade  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "..", "data", "turbines", "paper")


class LinAF:
    def __init__(s, p): s.a = np.deg2rad(p[:, 0]); s.cl = p[:, 1]; s.cd = p[:, 2]
    def evaluate(s, alpha, Re, return_cm=False):
        cl, cd = np.interp(alpha, s.a, s.cl), np.interp(alpha, s.a, s.cd)
        return (cl, cd, 0.0) if return_cm else (cl, cd)
    def derivatives(s, alpha, Re):
        h = 1e-6; c1, d1 = s.evaluate(alpha + h, Re); c0, d0 = s.evaluate(alpha - h, Re)
        return (c1 - c0) / 2 / h, 0.0, (d1 - d0) / 2 / h, 0.0


e = json.load(open(sys.argv[1]))["elements"]
files = {"NACA63-415": "naca63415.csv", "NACA63-418": "naca63418.csv", "NACA63-421": "naca63421.csv"}
pol = {k: LinAF(np.loadtxt(os.path.join(DATA, f), delimiter=",", comments="#", skiprows=2)) for k, f in files.items()}
rot = CCBlade(np.array(e["r_m"]), np.array(e["chord_m"]), np.rad2deg(np.array(e["twist_rad"])),
              [pol[n] for n in e["polar"]], 1.5, 38.75, B=3, rho=1.225, mu=1.81e-5, precone=0.0,
              tilt=0.0, yaw=0.0, shearExp=0.0, hubHt=83.0, nSector=1, tiploss=True, hubloss=True,
              wakerotation=True, usecd=True)
V = np.array([8.0, 10.0, 11.0, 12.0, 14.0, 16.0])
out, _ = rot.evaluate(V, np.full(len(V), 11.0), np.zeros(len(V)), coefficients=False)
res = {"settings": "windtrain paper rotor (exported blade), linear polars, 11 rpm, pitch 0, rho 1.225, "
                   "tip+hub loss, WISDEM 4.2.9 CCBlade",
       "wind_speed_m_s": V.tolist(), "power_w": [float(x) for x in out["P"]],
       "torque_n_m": [float(x) for x in out["Q"]], "thrust_n": [float(x) for x in out["T"]]}
json.dump(res, open(os.path.join(HERE, "ccblade_paper.json"), "w"), indent=1)
for v, p, q, t in zip(V, out["P"], out["Q"], out["T"]):
    print(f"V {v:4.1f}: P {p/1e6:.4f} MW Q {q/1e6:.4f} MN m T {t/1e3:.1f} kN")
