"""Time windtrain against pyconturb on the same IEC case, in the same run (not run in CI).

Case (reference/wind.md section 4): U = 10 m/s at 90 m, alpha = 0.2, IEC class A Kaimal, IEC
coherence, y in [-60, 60] m, z in [30, 150] m, N x N points, T s at dt = 0.1 s.

pyconturb's `iec3d` coherence is used because windtrain's `iec` applies the IEC form to u, v and w
(pyconturb's `iec` is u only). Needs: pip install pyconturb numpy; a built `windtrain` on PATH or
WINDTRAIN=/path/to/windtrain.

Usage: python compare_pyconturb.py [N=8] [T=600]
Prints one JSON line with both wall times, their ratio and the std of u, v, w at the centre node
(windtrain) and at the hub point if the grid has one (pyconturb).
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

N = int(sys.argv[1]) if len(sys.argv) > 1 else 8
T = float(sys.argv[2]) if len(sys.argv) > 2 else 600.0
DT = 0.1
exe = os.environ.get("WINDTRAIN", "windtrain")

with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "f.npz")
    t0 = time.perf_counter()
    r = subprocess.run(
        [exe, "wind", "--out", out, "--grid", f"{N}x{N}", "--size-m", "120x120",
         "--hub-height-m", "90", "--mean-speed-m-s", "10", "--spectrum", "iec",
         "--turbulence-class", "A", "--coherence", "iec", "--shear-exponent", "0.2",
         "--duration-s", str(T), "--dt-s", str(DT), "--seed", "1337", "--format", "json"],
        check=True, capture_output=True, text=True)
    t_wt = time.perf_counter() - t0
    summary = json.loads(r.stdout)
    u = np.load(out)["u"]
    i = N // 2
    wt_std = [float(u[c, :, i, i].std()) for c in range(3)]

from pyconturb import gen_spat_grid, gen_turb  # noqa: E402

spat = gen_spat_grid(np.linspace(-60, 60, N), np.linspace(30, 150, N))
t0 = time.perf_counter()
df = gen_turb(spat, T=T, nt=int(round(T / DT)), seed=1337, coh_model="iec3d",
              u_ref=10.0, z_ref=90.0, alpha=0.2, turb_class="A", l_c=340.2)
t_pc = time.perf_counter() - t0
cols = spat.columns
hub = [c for c in cols if abs(spat[c]["y"]) < 1e-9 and abs(spat[c]["z"] - 90) < 1e-9]
pc_std = [float(df[c].std()) for c in hub[:3]] if hub else None

print(json.dumps(dict(N=N, T=T, windtrain_s=round(t_wt, 3), windtrain_path=summary["path"],
                      pyconturb_s=round(t_pc, 2), ratio=round(t_pc / t_wt, 1),
                      windtrain_centre_std=wt_std, pyconturb_hub_std=pc_std)))
