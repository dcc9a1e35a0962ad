"""The examples run (short settings: WINDTRAIN_QUICK=1) and the Dask example equals a local run."""

import os
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("[0-9][0-9]_*.py"))
LOCAL = [p for p in EXAMPLES if "dask" not in p.name]


@pytest.mark.parametrize("path", LOCAL, ids=[p.name for p in LOCAL])
def test_example_runs(path, tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    pytest.importorskip("xarray")
    env = {**os.environ, "WINDTRAIN_QUICK": "1", "WINDTRAIN_OUT": str(tmp_path), "MPLBACKEND": "Agg"}
    p = subprocess.run([sys.executable, str(path)], env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert any(tmp_path.iterdir()), "the example wrote no output"


def test_dask_example_equals_a_local_run(monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setenv("WINDTRAIN_QUICK", "1")
    path = next(p for p in EXAMPLES if "dask" in p.name)
    mod = runpy.run_path(str(path))  # defines run_case/main without running __main__
    out = mod["main"]()
    import windtrain

    scenario = windtrain.Scenario(
        wind={"turbulence": False, "grid_ny": 8, "grid_nz": 8},
        simulation={"duration_s": 1.0, "transient_s": 0.3},
    )
    for k, sl in out.items():
        # Pickled to worker processes and back: the same numbers as in this process.
        assert sl == mod["run_case"](scenario, k)["rp_left"]["global_sl"]
