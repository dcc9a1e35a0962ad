"""Quickstart: run the paper's scenario end to end and plot the hub torque and load sharing.

    python examples/01_quickstart.py

Set WINDTRAIN_QUICK=1 for a few-second version (the tests do); figures go to
WINDTRAIN_OUT (default: ./windtrain-examples).
"""

import os
from pathlib import Path

import windtrain
from windtrain import plot

QUICK = os.environ.get("WINDTRAIN_QUICK") == "1"
OUT = Path(os.environ.get("WINDTRAIN_OUT", "windtrain-examples"))
OUT.mkdir(parents=True, exist_ok=True)

scenario = windtrain.Scenario()  # the paper's defaults (20 s, 32 x 32 grid, 11 m/s, seed 1)
if QUICK:
    scenario = scenario.replace(simulation={"duration_s": 1.5, "transient_s": 0.5}, wind={"grid_ny": 8, "grid_nz": 8})

result = windtrain.run_scenario(scenario, progress=not QUICK)
print(result)
for key, sl in result.global_sl().items():
    print(f"global SL {key}: {sl:.4f}")

plot.run_result(result).savefig(OUT / "01_run.png", dpi=120)
result.gear.to_dataframe().to_csv(OUT / "01_gear.csv")
