"""The paper's load-sharing figures: Figs. 12-15 (stiffness grids), 16-17 (eq. 41), 18-19, Table 3."""

import os
from pathlib import Path

import windtrain
from windtrain import paper, plot

QUICK = os.environ.get("WINDTRAIN_QUICK") == "1"
OUT = Path(os.environ.get("WINDTRAIN_OUT", "windtrain-examples"))
OUT.mkdir(parents=True, exist_ok=True)

scenario = windtrain.Scenario()
if QUICK:
    scenario = scenario.replace(
        simulation={"duration_s": 1.5, "transient_s": 0.5},
        wind={"grid_ny": 8, "grid_nz": 8},
        study={"paper": {"case_duration_s": 1.0, "case_transient_s": 0.3, "grid_points": 2}},
    )
show = not QUICK

grid = paper.stiffness_grid(scenario, x="sun", progress=show)  # Figs. 12-13
plot.stiffness_grid(grid, keys=("sl_rp_left", "sl_rp_right")).savefig(OUT / "05_fig12.png", dpi=120)
plot.stiffness_grid(grid, keys=("sl_sp_left", "sl_sp_right")).savefig(OUT / "05_fig13.png", dpi=120)

runs = paper.effect_runs(scenario, progress=show)  # eq. 41: five runs on one seed
contribution = runs.contribution()
for s in contribution["signals"]:
    print(s["signal"], "robust mean %:", {k: round(v, 1) for k, v in s["robust"]["mean_pct"].items()})
plot.contribution_rates(contribution, "sl_rp1_L").savefig(OUT / "05_fig16.png", dpi=120)
plot.dynamics_comparison(runs.dynamics(), ("Frp1_L", "Frp1_R")).savefig(OUT / "05_fig18.png", dpi=120)

table3 = paper.one_factor_table(scenario, "wind.shear_exponent", [0.0, 0.2] if QUICK else None)
plot.one_factor_table(table3).savefig(OUT / "05_table3.png", dpi=120)
