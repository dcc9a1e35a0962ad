"""Stage results equal the CLI's on the same configuration (wind field and its .bts, gear modes).

Separate binaries: equal within 1e-9 relative (see test_study.py for why not bit for bit).
"""

import numpy as np
import pytest

import windtrain


def test_wind_field_and_bts_equal_the_cli(cli, tmp_path):
    out = tmp_path / "cli.bts"
    summary = cli.json("wind", "--out", str(out), "--grid", "8x6", "--duration-s", "5", "--seed", "4")
    field = windtrain.generate_wind({"grid_ny": 8, "grid_nz": 6, "duration_s": 5.0, "seed": 4})
    hs = field.hub_statistics()
    np.testing.assert_allclose(hs["mean_m_s"], summary["hub"]["mean_m_s"], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(hs["std_m_s"], summary["hub"]["std_m_s"], rtol=1e-9)
    assert summary["path"] == field.report["path"]
    # The CLI's file read here holds this field's totals within half an int16 level.
    b = windtrain.read_bts(out)
    u = field.u
    level = (u.max(axis=(1, 2, 3)) - u.min(axis=(1, 2, 3))) / 65535.0
    assert (np.abs(b.u - u) <= level[:, None, None, None] * 0.5 + 1e-5).all()


def test_gear_modes_equal_the_cli(cli):
    summary = cli.json("gear", "modes")
    modes = windtrain.GearModel().modes()
    cli_f = np.array([m["frequency_hz"] for m in summary["modes"]])
    assert summary["dofs"] == windtrain.GearModel().dofs
    # Rigid-body mode: 0 up to rounding in both; the elastic modes within 1e-9 relative.
    np.testing.assert_allclose(np.sort(modes["frequency_hz"]), np.sort(cli_f), rtol=1e-9, atol=1e-6)
    assert [m["class"] for m in summary["modes"]] == list(modes["class"])
