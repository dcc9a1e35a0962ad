"""The command line and the Python module are thin callers of one layer: the same sweep numbers,
the same validation of front-end arguments, the same error classes, warnings through one channel."""

import csv
import warnings

import numpy as np
import pytest

import windtrain


def test_cli_and_python_sweeps_give_the_same_numbers(cli, tiny, tmp_path):
    axes = {"gearbox.sun_support_n_per_m": [1e7, 1e9]}
    scenario = tiny.replace(study={"sweep": [{"parameter": k, "values": v} for k, v in axes.items()]})
    f = tmp_path / "s.toml"
    f.write_text(scenario.to_toml())
    out = tmp_path / "cli"
    cli.json("run", str(f), "--out", str(out), "--threads", "1")
    with open(out / "sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    sw = windtrain.sweep(tiny, axes, out=tmp_path / "py", n_threads=1)
    # Same driver, same gear-only shortcut; the CLI binary and the extension are linked
    # separately, which moves the last bits (1e-15 measured, see test_study), never 1e-9.
    for key, col in [("rp_left", "SL_rp_L"), ("rp_right", "SL_rp_R"), ("sp_left", "SL_sp_L"), ("sp_right", "SL_sp_R")]:
        np.testing.assert_allclose(sw.grid(key), [float(r[col]) for r in rows], rtol=1e-9)
    # Python's sweep folder is the CLI's: the same sweep.csv layout.
    with open(tmp_path / "py" / "sweep.csv") as fh:
        assert next(csv.reader(fh)) == next(csv.reader(open(out / "sweep.csv")))


def test_a_failed_sweep_case_is_recorded_not_raised(tiny):
    # One value the field refuses (a negative stiffness) among valid ones: the sweep goes on and
    # the failed case is NaN, as the CLI's sweep.csv records it with its message.
    axes = {"gearbox.sun_support_n_per_m": [1e8, -1.0]}
    with pytest.warns(windtrain.WindtrainWarning, match="1 of 2 sweep cases failed"):
        sw = windtrain.sweep(tiny, axes, n_threads=1)
    g = sw.grid("rp_left")
    assert np.isfinite(g[0]) and np.isnan(g[1])


def test_rotor_arguments_are_validated_like_the_cli(cli, turbine_args=("--turbine", "paper")):
    t = windtrain.Turbine()
    for kwargs, flags, name in [
        ({"tsr": 1e6}, ["--tsr", "1e6"], "tsr"),
        ({"rotor_speed_rpm": 1e4}, ["--rpm", "1e4"], "rotor_speed_rpm"),
        ({}, ["--wind-speed-m-s", "1e-6"], "wind_speed_m_s"),
        ({"tsr": float("nan")}, ["--tsr", "NaN"], "tsr"),
    ]:
        speed = 1e-6 if "--wind-speed-m-s" in flags else 11.0
        with pytest.raises(windtrain.ConfigError, match=name):
            t.steady_point(speed, **kwargs)
        p = cli.run("rotor", *turbine_args, *flags, check=False)
        # Bad input: exit code 2 and the same field named, on one line.
        assert p.returncode == 2, p.stderr
        assert name in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
    with pytest.raises(windtrain.ConfigError, match="wind_speed_m_s"):
        t.performance_table([5.0], [0.0], wind_speed_m_s=0.0)
    p = cli.run("rotor", "table", "--wind-speed-m-s", "0", "--out", "/dev/null", check=False)
    assert p.returncode == 2 and "wind_speed_m_s" in p.stderr, p.stderr


def test_thread_bound_is_the_same(cli):
    with pytest.raises(windtrain.ConfigError, match=r"\[1, 1024\]"):
        windtrain.run_scenario(None, n_threads=100000)
    p = cli.run("gear", "static", "--threads", "100000", check=False)
    assert p.returncode == 2 and "[1, 1024]" in p.stderr, p.stderr


def test_error_classes_and_warnings():
    # Every windtrain exception, bad input included, is a WindtrainError.
    assert issubclass(windtrain.ConfigError, windtrain.WindtrainError)
    assert issubclass(windtrain.ConfigError, ValueError)
    assert issubclass(windtrain.WindtrainWarning, UserWarning)
    # The gear model's mesh-stiffness check reaches Python as a warning, each message once.
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        windtrain.GearModel({"sun_planet_mesh_n_per_m": 9e10})
    msgs = [str(x.message) for x in w if issubclass(x.category, windtrain.WindtrainWarning)]
    assert msgs and len(msgs) == len(set(msgs))
    assert all("ISO 6336" in m for m in msgs)


def test_gear_channel_names_are_defined_once_in_rust(tiny):
    # The CLI's gear.csv columns and the Python table's come from one Rust list.
    from windtrain import _windtrain

    names = [n for n, _ in _windtrain._gear_channels(3)]
    assert names[:2] == ["Fsp1_L", "Fsp2_L"] and names[-1] == "sl_rp3_R" and len(names) == 24
    pytest.importorskip("pandas")
    g = windtrain.run_scenario(tiny).gear
    assert list(g.to_dataframe().columns[: len(names)]) == names
