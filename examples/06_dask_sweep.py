"""A support-stiffness sweep mapped over a Dask LocalCluster (every windtrain object pickles).

    pip install "dask[distributed]"
    python examples/06_dask_sweep.py

Each task runs one scenario with n_threads=1 (the cluster provides the parallelism; one rayon
thread per task avoids oversubscribing the cores). The same numbers come out of
windtrain.sweep(...) on one machine.
"""

import os

import numpy as np
from dask.distributed import Client, LocalCluster

import windtrain

QUICK = os.environ.get("WINDTRAIN_QUICK") == "1"


def run_case(scenario: windtrain.Scenario, k_sun_n_per_m: float) -> dict:
    """One case: the global load sharing of the scenario with this sun support stiffness."""
    s = scenario.replace(gearbox={"sun_support_n_per_m": k_sun_n_per_m})
    return windtrain.run_scenario(s, n_threads=1).load_sharing


def main() -> dict[float, float]:
    scenario = windtrain.Scenario(wind={"turbulence": False})
    if QUICK:
        scenario = scenario.replace(simulation={"duration_s": 1.0, "transient_s": 0.3}, wind={"grid_ny": 8, "grid_nz": 8})
    k_sun = np.logspace(6, 9, 2 if QUICK else 8)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            futures = client.map(run_case, [scenario] * len(k_sun), k_sun)
            results = client.gather(futures)
    out = {float(k): r["rp_left"]["global_sl"] for k, r in zip(k_sun, results, strict=True)}
    for k, sl in out.items():
        print(f"K_s = {k:9.3g} N/m: SL_rp^L = {sl:.5f}")
    return out


if __name__ == "__main__":
    main()
