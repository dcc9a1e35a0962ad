"""The turbulent wind field: generate, inspect as numpy/xarray, write a TurbSim .bts, plot Fig. 7."""

import os
from pathlib import Path

import numpy as np

import windtrain
from windtrain import plot

QUICK = os.environ.get("WINDTRAIN_QUICK") == "1"
OUT = Path(os.environ.get("WINDTRAIN_OUT", "windtrain-examples"))
OUT.mkdir(parents=True, exist_ok=True)

config = windtrain.WindConfig(duration_s=10.0 if QUICK else 600.0)
if QUICK:
    config = config.replace(grid_ny=8, grid_nz=8)
field = windtrain.generate_wind(config, progress=not QUICK)
print(field, field.report["path"])

u = field.u  # (3, nt, ny, nz), m/s, like openfast-io's TurbSimFile["u"]
hub = field.velocity(0.0, config.hub_height_m, field.t)  # (nt, 3)
print(f"hub u: mean {hub[:, 0].mean():.2f} m/s, TI {hub[:, 0].std() / hub[:, 0].mean():.3f}")
print("largest |u'|:", float(np.abs(field.fluctuations[0]).max()), "m/s")

field.write_bts(OUT / "02_wind.bts")
ds = field.to_xarray()  # dims (time, y, z), units in attrs
print(ds)
plot.wind_plane(field, times_s=(3.0, 6.0, 9.0)).savefig(OUT / "02_fig7.png", dpi=120)
