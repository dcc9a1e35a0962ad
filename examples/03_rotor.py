"""The BEM rotor: a steady point, a Cp table (ROSCO format), and Figs. 9-11."""

import os
from pathlib import Path

import numpy as np

import windtrain
from windtrain import paper, plot

QUICK = os.environ.get("WINDTRAIN_QUICK") == "1"
OUT = Path(os.environ.get("WINDTRAIN_OUT", "windtrain-examples"))
OUT.mkdir(parents=True, exist_ok=True)

turbine = windtrain.Turbine()  # the paper's 1.5 MW rotor, 11 rpm
point = turbine.steady_point(11.0)
print(f"11 m/s: P = {point['power_w'] / 1e6:.3f} MW, Cp = {point['cp']:.3f}, TSR = {point['tsr']:.2f}")

n = 5 if QUICK else 25
table = turbine.performance_table(np.linspace(3, 12, n), np.linspace(-2, 10, 4 if QUICK else 13))
(OUT / "03_Cp_Ct_Cq.txt").write_text(table["rosco_text"])
i, j = np.unravel_index(np.argmax(table["cp"]), table["cp"].shape)
print(f"max Cp {table['cp'][i, j]:.3f} at TSR {table['tsr'][i]:.2f}, pitch {table['pitch_deg'][j]:.1f} deg")

scenario = windtrain.Scenario()
if QUICK:
    scenario = scenario.replace(wind={"grid_ny": 8, "grid_nz": 8})
revolution = paper.torque_over_revolution(scenario)
plot.torque_over_revolution(revolution).savefig(OUT / "03_figs9-11.png", dpi=120)
