"""SciPy peer for the gear stage (not run in CI).

What a Python user of a 44-DOF lumped-parameter gear model would write: M q'' + C q' + K q = F(t)
with dense matrices, integrated by scipy.integrate.solve_ivp (RK45) and by a hand NumPy RK4 loop.
The system is exported from windtrain (same matrices, forcing and start state):

    cargo run --release -p windtrain-gear --example export_gear_system -- /tmp/gear_system.json 1.0
    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python3 scripts/peers/gear/scipy_peer.py /tmp/gear_system.json

Prints wall times per simulated second and the difference of the final state from windtrain's.
"""
import json
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

d = json.load(open(sys.argv[1] if len(sys.argv) > 1 else "/tmp/gear_system.json"))
n = d["n"]
m = np.array(d["mass"])
K = np.array(d["k"])
C = np.array(d["c"])
f0 = np.array(d["f0"])
fc = np.array(d["fc"])
fs = np.array(d["fs"])
w = d["mesh_frequency_rad_s"]
T = d["t_end_s"]
q0 = np.array(d["q0"])
qr = np.array(d["rust_final_q"])
minv = 1.0 / m
MK = minv[:, None] * K
MC = minv[:, None] * C
ls = np.arange(1, fc.shape[0] + 1)


def force(t):
    return f0 + np.cos(ls * w * t) @ fc + np.sin(ls * w * t) @ fs


def rhs(t, y):
    x = y[:n]
    v = y[n:]
    return np.concatenate((v, minv * force(t) - MK @ x - MC @ v))


# The paper's boundary condition leaves the rigid-body rotation free; windtrain removes the
# component that round-off feeds into it, so compare states with it projected out.
evals, evecs = np.linalg.eigh((K / np.sqrt(m)[:, None]) / np.sqrt(m)[None, :])
u = evecs[:, np.argmin(np.abs(evals))]
r = u / np.sqrt(m)


def elastic(x):
    return x - r * (r @ (m * x)) / (r @ (m * r))


y0 = np.concatenate((q0, np.zeros(n)))
osc = np.abs(qr - q0).max()  # scale of the motion about the start state
print(f"windtrain RK4: {d['rust_step_count']} steps of {d['rust_step_s']:.4e} s, "
      f"{d['rust_wall_s']:.3f} s wall for {T} s")
for kw in [{}, {"rtol": 1e-6, "atol": 1e-12}]:
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, T), y0, method="RK45", **kw)
    wall = time.perf_counter() - t0
    dq = np.abs(elastic(sol.y[:n, -1]) - elastic(qr)).max()
    print(f"scipy RK45 {kw or 'default tol'}: {wall:.3f} s wall for {T} s "
          f"({wall / T:.3f} s per simulated s), nfev {sol.nfev}, steps {len(sol.t) - 1}, "
          f"max |q - q_windtrain| = {dq:.3e} m ({dq / osc:.2e} of the motion)")


def rk4(h, steps):
    x = q0.copy()
    v = np.zeros(n)
    t = 0.0
    acc = lambda t, x, v: minv * force(t) - MK @ x - MC @ v
    for _ in range(steps):
        a1 = acc(t, x, v)
        x2 = x + 0.5 * h * v; v2 = v + 0.5 * h * a1; a2 = acc(t + 0.5 * h, x2, v2)
        x3 = x + 0.5 * h * v2; v3 = v + 0.5 * h * a2; a3 = acc(t + 0.5 * h, x3, v3)
        x4 = x + h * v3; v4 = v + h * a3; a4 = acc(t + h, x4, v4)
        x = x + h / 6 * (v + 2 * v2 + 2 * v3 + v4)
        v = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        t += h
    return x


h = d["rust_step_s"]
steps = int(round(T / h))
t0 = time.perf_counter()
x = rk4(h, steps)
wall = time.perf_counter() - t0
dq = np.abs(elastic(x) - elastic(qr)).max()
print(f"numpy RK4 same step: {wall:.3f} s wall for {T} s ({wall / T:.3f} s per simulated s), "
      f"max |q - q_windtrain| = {dq:.3e} m")
