"""Campaigns from Python: the progress bar counts cases (done / total) with the case running and
the time left; failing cases are recorded, the others run, the run raises SimulationError listing
them; collect needs allow_incomplete; a rerun retries the failed case."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest

import windtrain
from windtrain import _progress

CAMPAIGN: dict[str, Any] = {
    "seed": 5,
    "seeds_per_bin": 1,
    "duration_s": 6.0,
    "transient_s": 1.0,
    "climate": {"cut_in_m_s": 8.0, "cut_out_m_s": 16.0, "bin_width_m_s": 4.0},
    "base": {"aero": {"control": {"mode": "fixed-speed-pitch"}}, "wind": {"grid_ny": 8, "grid_nz": 8}},
}

# A fixed gear step far above the RK4 stability limit (about 1.3e-5 s): the case is refused.
BAD_STEP_S = 0.002


class _Bar:
    """Records what the campaign draws (the tqdm calls it makes)."""

    made: list[_Bar] = []

    def __init__(self, desc: str = "", total: int = 0, unit: str = "it") -> None:
        self.desc, self.total, self.n = desc, total, 0
        self.postfixes: list[str] = []
        _Bar.made.append(self)

    def update(self, k: int) -> None:
        self.n += k

    def set_postfix_str(self, s: str, refresh: bool = True) -> None:
        self.postfixes.append(s)

    def refresh(self) -> None:
        pass

    def close(self) -> None:
        pass


def test_progress_counts_cases_and_shows_the_running_case_and_time_left(tmp_path, monkeypatch):
    _Bar.made = []
    monkeypatch.setattr(_progress, "bar_class", lambda: _Bar)
    # The bar is drawn every 50 ms, so a case shorter than that may never be seen running (the
    # exact integrator runs a 6 s case in about that): RK4 over 20 s makes each case last about
    # 0.5 s, ten draws. The line's exact text is tested in the campaign crate (run.rs) without
    # timing.
    slow = copy.deepcopy(CAMPAIGN)
    slow["duration_s"] = 20.0
    slow["base"]["gear_solver"] = {"integrator": "rk4"}
    windtrain.campaign(slow, out=tmp_path, n_threads=1, progress=True)
    assert len(_Bar.made) == 1
    bar = _Bar.made[0]
    assert bar.desc == "cases"
    assert (bar.n, bar.total) == (2, 2)
    assert any("running b0" in p for p in bar.postfixes), bar.postfixes
    # After the first case the time left is estimated (while the second runs).
    assert any("running b01-y00-s00" in p and "s left" in p for p in bar.postfixes), bar.postfixes


def test_failing_cases_are_listed_and_collect_needs_allow_incomplete(tmp_path):
    bad = copy.deepcopy(CAMPAIGN)
    # The campaign default is the exact integrator, which takes no step: ask for RK4.
    bad["base"]["gear_solver"] = {"step_s": BAD_STEP_S, "integrator": "rk4"}
    with pytest.raises(windtrain.SimulationError, match="2 of 2 campaign cases failed") as e:
        windtrain.campaign(bad, out=tmp_path / "bad", n_threads=1)
    assert "b00-y00-s00" in str(e.value) and "b01-y00-s00" in str(e.value)
    assert (tmp_path / "bad" / "cases" / "b01-y00-s00.error.json").exists()

    out = tmp_path / "good"
    paths = windtrain.campaign_plan(CAMPAIGN, out=out)
    # An edited case file no longer matches the hash of what it runs: refused, nothing run.
    broken = Path(paths[1])
    case = json.loads(broken.read_text())
    case["scenario"]["gear_solver"]["step_s"] = BAD_STEP_S
    edited = tmp_path / "edited.json"
    edited.write_text(json.dumps(case))
    with pytest.raises(windtrain.ConfigError):
        windtrain.run_case(edited, out=out, n_threads=1)
    # One case of two done: collect names the other and needs allow_incomplete.
    windtrain.run_case(paths[0], out=out, n_threads=1)
    with pytest.raises(windtrain.ConfigError, match="b01-y00-s00"):
        windtrain.collect(out)
    res = windtrain.collect(out, allow_incomplete=True)
    assert res.incomplete is not None and res.incomplete["hours_left_out"] > 0.0
    assert "Incomplete campaign" in (out / "report.html").read_text()
    # The one command retries the failed case (from the campaign's own case file).
    res = windtrain.campaign(CAMPAIGN, out=out, n_threads=1)
    assert res.failed == [] and res.incomplete is None
    assert not (out / "cases" / "b01-y00-s00.error.json").exists()
