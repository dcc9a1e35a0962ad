"""Regression tests of the second Python review's friction points (issue 21, Python section):
netCDF extra and readers, typed and comparable results, OpenFAST channel names, warnings once at
the user's line, the steady controlled power curve, progress units, reprs, self-contained docs."""

from __future__ import annotations

import keyword
import os
import pickle
import re
import stat
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import windtrain
from windtrain import _progress, _warnings
from windtrain.results import _unit_of

ROOT = Path(__file__).resolve().parents[2]

#: A small turbulent field: 6 s, 8 x 8 points, the paper's 11 m/s (TI about 11 %).
SMALL = {"duration_s": 6.0, "grid_ny": 8, "grid_nz": 8}


@pytest.fixture(scope="module")
def field():
    return windtrain.generate_wind(SMALL, n_threads=1)


# ---- units (F5) -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "unit"),
    [
        ("rotor_speed_series_rad_s", "rad/s"),  # was "s"
        ("generator_speed_rad_s", "rad/s"),
        ("generator_damping_n_m_s_per_rad", "N m s/rad"),  # was "rad"
        ("rho_kg_m3", "kg/m^3"),  # was "1"
        ("low_speed_shaft_n_m_per_rad", "N m/rad"),
        ("planet_support_n_per_m", "N/m"),
        ("hub_wind_speed_m_s", "m/s"),
        ("hub_torque_n_m", "N m"),
        ("duration_s", "s"),
        ("pitch_rad", "rad"),
        ("tsr", "1"),
    ],
)
def test_unit_of_reads_the_whole_suffix(name, unit):
    assert _unit_of(name) == unit


def test_rotor_run_units_attribute(field):
    pytest.importorskip("pandas")
    rr = windtrain.Turbine().simulate(field, {"duration_s": 2.0, "dt_s": 0.05})
    units = rr.to_dataframe().attrs["units"]
    assert units["rotor_speed_series_rad_s"] == "rad/s"
    assert units["hub_torque_n_m"] == "N m" and units["pitch_rad"] == "rad"


# ---- OpenFAST channel names (F5) ---------------------------------------------------------------


def test_rotor_run_openfast_names_for_a_controlled_run():
    pytest.importorskip("pandas")
    t5 = windtrain.Turbine({"kind": "nrel5mw"})
    f = windtrain.generate_wind({**SMALL, "mean_speed_m_s": 13.0, "grid_width_m": 150.0,
                                 "grid_height_m": 150.0, "hub_height_m": 90.0, "duration_s": 4.0})
    rr = t5.simulate(f, {"duration_s": 3.0, "dt_s": 0.02,
                         "control": {"mode": "variable-speed", "discon": "nrel5mw"}})
    df = rr.to_dataframe(names="openfast")
    u = df.attrs["units"]
    for ch, unit in [("RotSpeed", "rpm"), ("BldPitch1", "deg"), ("BldPitch3", "deg"), ("GenTq", "kN-m"),
                     ("GenPwr", "kW"), ("GenSpeed", "rpm"), ("RotTorq", "kN-m"), ("RotThrust", "kN"),
                     ("RotPwr", "kW"), ("RootMyc1", "kN-m"), ("RootMxc2", "kN-m"), ("Azimuth", "deg"),
                     ("RtAeroMxh", "N-m")]:
        assert ch in df.columns and u[ch] == unit, ch
    assert df.index.name == "Time" and u["Time"] == "s"
    np.testing.assert_allclose(df["RotSpeed"], rr.rotor_speed_series_rad_s * 30 / np.pi, rtol=1e-15)
    np.testing.assert_allclose(df["GenPwr"], rr.electrical_power_w / 1e3, rtol=1e-15)
    np.testing.assert_allclose(df["RotTorq"], rr.shaft_torque_n_m / 1e3, rtol=1e-15)
    np.testing.assert_allclose(df["BldPitch2"], np.degrees(rr.pitch_rad), rtol=1e-15)
    # ElastoDyn's RotPwr is shaft torque x rotor speed (kN-m x rad/s = kW).
    np.testing.assert_allclose(df["RotPwr"], df["RotTorq"] * rr.rotor_speed_series_rad_s, rtol=1e-12)


def test_prescribed_run_shaft_channels_are_the_aerodynamic_ones(field):
    pytest.importorskip("pandas")
    rr = windtrain.Turbine().simulate(field, {"duration_s": 2.0, "dt_s": 0.05})
    df = rr.to_dataframe(names="openfast")
    # A rigid shaft at constant speed carries the aerodynamic torque unchanged, so RotPwr (shaft
    # torque x speed) equals AeroDyn's RtAeroPwr, which the Rust side computes on its own.
    np.testing.assert_allclose(df["RotPwr"] * 1e3, df["RtAeroPwr"], rtol=1e-12)
    np.testing.assert_allclose(df["RotTorq"] * 1e3, rr.hub_torque_n_m, rtol=1e-15)
    aero = windtrain.aero_stage({"simulation": {"duration_s": 1.0, "transient_s": 0.5}, "wind": {"grid_ny": 8, "grid_nz": 8}})
    da = aero.to_dataframe(names="openfast")
    assert {"Azimuth", "RtAeroMxh", "RotTorq", "RotThrust", "RotPwr"} <= set(da.columns)
    with pytest.raises(ValueError, match="names"):
        rr.to_dataframe(names="OpenFAST ")


# ---- typed, completable, comparable results (F6, L5) ------------------------------------------


def _results(field):
    gear = windtrain.GearModel().simulate(1.3e6, {"duration_s": 0.3, "transient_s": 0.1})
    t = windtrain.Turbine()
    return {
        "GearRun": gear,
        "RotorRun": t.simulate(field, {"duration_s": 1.0, "dt_s": 0.05}),
        "SteadyPoint": t.steady_point(11.0),
        "PerformanceTable": t.performance_table([6.0, 8.0], [0.0, 2.0]),
        "Modes": windtrain.GearModel().modes(),
    }


def test_every_result_field_is_annotated_and_completes(field):
    for name, r in _results(field).items():
        hints = {k for c in type(r).__mro__ for k in getattr(c, "__annotations__", {})
                 if not k.startswith("_")}
        keys = {k for k in r.keys() if k.isidentifier() and not keyword.iskeyword(k)}
        assert keys <= hints, (name, sorted(keys - hints))  # every field typed
        assert hints <= set(r.keys()), (name, sorted(hints - set(r.keys())))  # no phantom field
        assert keys <= set(dir(r)), name  # IPython completes from dir()


def test_results_compare_equal_after_pickle(field, tiny):
    cases = _results(field)
    cases["RunResult"] = windtrain.run_scenario(tiny, n_threads=1)
    for name, r in cases.items():
        back = pickle.loads(pickle.dumps(r, protocol=5))
        assert back == r, name
        assert not (back != r), name
    g = cases["GearRun"]
    other = windtrain.GearModel().simulate(1.2e6, {"duration_s": 0.3, "transient_s": 0.1})
    assert other != g
    with pytest.raises(TypeError):
        hash(g)


def test_mypy_catches_a_misspelt_result_field(tmp_path):
    pytest.importorskip("mypy")
    script = tmp_path / "typo.py"
    script.write_text(
        "import windtrain\n"
        "rr = windtrain.Turbine().simulate(windtrain.generate_wind())\n"
        "x: float = rr.rotor_speed_rad_s\n"
        "y = rr.rotor_sped_rpm\n"
        "g = windtrain.GearModel().simulate(1e6)\n"
        "z = g.sun_planet_force_n.shape\n"
        "w = g.sun_planet_forces_n\n"
    )
    p = subprocess.run([sys.executable, "-m", "mypy", "--no-incremental", str(script)],
                       capture_output=True, text=True, cwd=tmp_path)
    errors = [ln for ln in p.stdout.splitlines() if ": error:" in ln]
    assert len(errors) == 2, p.stdout
    assert "rotor_sped_rpm" in errors[0] and "sun_planet_forces_n" in errors[1]


def test_fatigue_imports_with_the_package():
    code = "import windtrain; print(windtrain.fatigue.__name__, 'fatigue' in dir(windtrain))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["windtrain.fatigue", "True"]


# ---- OpenFAST aero series from the data in hand (F14) -------------------------------------------


def test_aero_series_needs_no_file(tmp_path, monkeypatch):
    sys.path.insert(0, str(Path(__file__).parent))
    from openfast_fixture import ramp_channels, write_outb

    t, ch = ramp_channels(nt=50)
    path = tmp_path / "tmp.outb"
    write_outb(path, t, ch, file_id=3)
    of = windtrain.read_openfast(path)
    expected = of.aero_series()
    path.unlink()  # the review's F14: aero_series() re-read the file by its stored path
    monkeypatch.chdir(tmp_path.parent)
    again = pickle.loads(pickle.dumps(of)).aero_series()
    assert again == expected


# ---- netCDF and npz readers (F4, F10) ----------------------------------------------------------


def test_netcdf_round_trip_and_mode(field, tmp_path):
    pytest.importorskip("xarray")
    pytest.importorskip("netCDF4")
    path = tmp_path / "field.nc"
    field.write(path)
    umask = os.umask(0)
    os.umask(umask)
    # The umask's mode, as .bts and .npz get it (mkstemp's 0600 was the bug).
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
    back = windtrain.read_wind(path)
    # Bit for bit: u = f32(u' + m) and u - m is exact in float32 while u lies within [m/2, 2m]
    # (Sterbenz), which holds for a field with TI ~ 11 %.
    np.testing.assert_array_equal(back.u, field.u)
    # The file holds totals, so the fluctuations come back as u - m: within half a float32 ulp
    # of the total speed (the low bits a total cannot carry).
    half_ulp = float(np.spacing(np.float32(np.abs(field.u).max()))) / 2
    np.testing.assert_allclose(back.fluctuations, field.fluctuations, rtol=0, atol=half_ulp)
    assert back.config == field.config
    import xarray as xr

    with xr.open_dataset(path) as ds:
        again = windtrain.WindField.from_xarray(ds.load())
    np.testing.assert_array_equal(again.u, field.u)
    np.testing.assert_array_equal(windtrain.WindField.from_xarray(field.to_xarray(), field.config).u, field.u)
    assert not list(tmp_path.glob("*.part"))


def test_npz_round_trip(field, tmp_path):
    path = tmp_path / "field.npz"
    field.write(path)
    back = windtrain.read_wind(path)
    np.testing.assert_array_equal(back.u, field.u)
    assert back.config == field.config


def test_reader_errors_name_the_file(field, tmp_path):
    pytest.importorskip("xarray")
    with pytest.raises(windtrain.ConfigError, match=r"x\.h5.*unknown extension"):
        windtrain.read_wind(tmp_path / "x.h5")
    ds = field.to_xarray()
    with pytest.raises(windtrain.ConfigError, match="windtrain_config"):
        windtrain.WindField.from_xarray(ds)  # to_xarray() keeps no config: give it
    other = {**SMALL, "grid_ny": 9}
    with pytest.raises(windtrain.ConfigError, match=r"dataset: velocities of shape \(3, 60, 8, 8\)"):
        windtrain.WindField.from_xarray(ds, other)


def test_total_velocities_are_not_fluctuations(field):
    # The review's F10: open_dataset(...).u given to from_arrays added the mean flow twice.
    with pytest.raises(windtrain.ConfigError, match=r"u component has mean 1\d\.\d+ m/s.*from_xarray") as e:
        windtrain.WindField.from_arrays(field.config, np.asarray(field.u))
    assert e.value.field == "fluctuations"
    # Real fluctuations pass: their box mean is a small fraction of sigma.
    ok = windtrain.WindField.from_arrays(field.config, np.asarray(field.fluctuations))
    np.testing.assert_array_equal(ok.u, field.u)


def test_the_xarray_extra_brings_a_netcdf_engine():
    text = (ROOT / "pyproject.toml").read_text()
    extras = re.search(r"\[project\.optional-dependencies\](.*?)\n\[", text, re.S).group(1)
    for name in ("xarray", "netcdf"):
        line = re.search(rf"^{name} = \[(.*)\]$", extras, re.M).group(1)
        assert '"netCDF4"' in line and '"xarray"' in line, name


# ---- warnings (F8) -----------------------------------------------------------------------------


def test_the_papers_default_gearbox_does_not_warn(tiny):
    with warnings.catch_warnings():
        warnings.simplefilter("error", windtrain.WindtrainWarning)
        windtrain.GearModel()
        windtrain.gear_stage(tiny, windtrain.aero_stage(tiny, n_threads=1), n_threads=1)


def test_a_users_stiffness_warns_once_at_the_users_line(tiny):
    stiff = {"sun_planet_mesh_n_per_m": 9e10}
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        windtrain.GearModel(stiff)
        windtrain.GearModel(stiff)
        windtrain.gear_stage(tiny.replace(gearbox=stiff), windtrain.aero_stage(tiny, n_threads=1), n_threads=1)
    ww = [x for x in w if issubclass(x.category, windtrain.WindtrainWarning)]
    msgs = [str(x.message) for x in ww]
    # One message for GearModel, one with the scenario's "gearbox: " prefix; each shown once.
    assert len(msgs) == 2 and len(set(msgs)) == 2, msgs
    assert all("sun_planet_mesh_n_per_m = 9.000e10" in m for m in msgs)
    # Both point at this file, the second through the Python wrapper windtrain/_api.py.
    assert all(x.filename == __file__ for x in ww), [x.filename for x in ww]
    # A different value is a different message, shown too.
    with pytest.warns(windtrain.WindtrainWarning, match="8.000e10"):
        windtrain.GearModel({"sun_planet_mesh_n_per_m": 8e10})


def test_emit_skips_the_package_frames():
    def from_package_frame():
        # A frame whose file lies inside windtrain/ (as windtrain/_api.py's do).
        code = compile("emit(['x'])", os.path.join(os.path.dirname(_warnings.__file__), "_fake.py"), "exec")
        exec(code, {"emit": _warnings.emit})

    with pytest.warns(windtrain.WindtrainWarning) as w:
        from_package_frame()
    assert w[0].filename == __file__


# ---- steady controlled power curve (F9) -------------------------------------------------------


def test_steady_controlled_power_curve_nrel5mw():
    pd = pytest.importorskip("pandas")
    t5 = windtrain.Turbine({"kind": "nrel5mw"})
    v = np.array([5.0, 6.0, 7.0, 8.0, 10.0, 11.0, 11.5, 12.0, 14.0, 18.0, 25.0])
    df = windtrain.steady_points(t5, v, control={"mode": "variable-speed", "discon": "nrel5mw"})
    assert isinstance(df, pd.DataFrame) and list(df.index) == list(v)
    sch = df.attrs["schedule"]
    assert sch["tsr"] == pytest.approx(7.5) and sch["rated_rotor_speed_rpm"] == pytest.approx(12.1, abs=1e-3)
    r2 = df[df.region == "2"]
    assert len(r2) >= 3
    # Region 2: the same TSR and pitch give the same Cp, so P = 1/2 rho A Cp V^3 scales as V^3.
    np.testing.assert_allclose(r2.tsr, sch["tsr"], rtol=1e-12)
    np.testing.assert_allclose(r2.cp, r2.cp.iloc[0], rtol=1e-9)
    np.testing.assert_allclose(r2.power_w / r2.index.values**3, r2.power_w.iloc[0] / r2.index[0] ** 3, rtol=1e-9)
    r3 = df[df.region == "3"]
    # Region 3: rated electrical power (the bisection stops at 1e-6 deg, ~1 W), rated speed,
    # pitch growing with the wind.
    np.testing.assert_allclose(r3.electrical_power_w, 5e6, rtol=1e-5)
    np.testing.assert_allclose(r3.rotor_speed_rpm, sch["rated_rotor_speed_rpm"], rtol=1e-12)
    assert np.all(np.diff(r3.pitch_deg) > 0)
    assert (df.rotor_speed_rpm <= sch["rated_rotor_speed_rpm"] + 1e-9).all()
    # Jonkman et al. (2009), NREL/TP-500-38060: rated at 11.4 m/s, and the steady pitch at
    # 25 m/s is about 23 deg; a BEM with the same deck lands within a few tenths of a m/s and
    # two degrees.
    rated = df.index[df.region == "3"].min()
    assert 11.0 < rated <= 12.0
    assert 20.0 < df.loc[25.0, "pitch_deg"] < 25.0
    assert (df.loc[[5.0, 6.0], "power_w"] > 0).all()


def test_steady_control_errors_and_numpy_speeds():
    t = windtrain.Turbine()
    with pytest.raises(ValueError, match="rated_power_w"):
        windtrain.steady_points(t, [8.0], control={})
    with pytest.raises(ValueError, match="unknown key.*rated_pwr"):
        windtrain.steady_points(t, [8.0], control={"rated_pwr": 1.5e6})
    with pytest.raises(ValueError, match="control.mode"):
        windtrain.steady_points(t, [8.0], control={"mode": "fixed-speed-pitch", "rated_power_w": 1.5e6})
    pytest.importorskip("pandas")
    df = windtrain.steady_points(t, np.float64(8.0))  # a numpy scalar, too
    assert len(df) == 1


# ---- campaign K_gamma dtypes (F21) -----------------------------------------------------------


def test_k_gamma_columns_have_numeric_dtypes():
    pytest.importorskip("pandas")
    from windtrain import CampaignResults

    bins = [
        {"lower_n_m": 0.0, "upper_n_m": 1.0, "samples": 10, "k_gamma_mean": 1.1, "k_gamma_max": 1.2,
         "exceeds_standard": False, "planet_mean_load_n": [1.0]},
        {"lower_n_m": 1.0, "upper_n_m": 2.0, "samples": 0, "k_gamma_mean": None, "k_gamma_max": None,
         "exceeds_standard": None, "planet_mean_load_n": []},
    ]
    res = CampaignResults({"k_gamma_ring_planet": {"bins": bins, "standard_k_gamma": 1.16, "n_planets": 3}})
    df = res.k_gamma("ring_planet")
    assert str(df["exceeds_standard"].dtype) == "boolean"
    assert df["k_gamma_mean"].dtype == np.float64 and np.isnan(df["k_gamma_mean"].iloc[1])
    assert df["exceeds_standard"].iloc[0] is np.False_ or df["exceeds_standard"].iloc[0] == False  # noqa: E712


# ---- progress units (F18), reprs (F19), docstrings (F13), docs (L1) ----------------------------


def test_progress_bars_name_what_they_count(monkeypatch):
    made = []

    class Bar:
        def __init__(self, **kw):
            made.append(kw)

        def update(self, n):
            pass

        def refresh(self):
            pass

        def set_postfix_str(self, *a):
            pass

        def close(self):
            pass

    monkeypatch.setattr(_progress, "bar_class", lambda: Bar)
    windtrain.GearModel().simulate(1.3e6, {"duration_s": 0.2, "transient_s": 0.1}, progress=True)
    assert made and made[0]["unit"].strip() == "samples" and made[0]["desc"] == "gear"
    assert _progress.unit_for("rotor") == "steps" and _progress.unit_for("sweep") == "cases"


def test_short_reprs(field, tmp_path):
    assert re.search(r"dt_s=0\.1,", repr(field)), repr(field)
    field.write_bts(tmp_path / "f.bts")
    r = repr(windtrain.read_bts(tmp_path / "f.bts"))
    assert "000000" not in r and "dt_s=0.1," in r, r


def test_run_result_repr_is_short(tiny):
    s = windtrain.Scenario(simulation={"duration_s": 1.5, "transient_s": 0.5},
                           wind={"grid_ny": 8, "grid_nz": 8}, turbine={"tip_loss": False})
    r = repr(windtrain.run_scenario(s, n_threads=1))
    assert r.startswith("RunResult(turbine='paper', duration_s=1.5, seed=1,") and len(r) < 200, r
    assert "drivetrain" not in r


def test_gear_simulate_docstring_follows_the_result():
    doc = windtrain.GearModel.simulate.__doc__
    assert "GearRun" in doc and "sun_planet_force_n" in doc and "mesh_force_n" not in doc
    assert not doc.rstrip().endswith("...")


def test_docs_cite_nothing_outside_the_repository():
    files = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
             *sorted((ROOT / "python" / "windtrain").glob("*.py*"))]
    bad = []
    for f in files:
        for i, line in enumerate(f.read_text().splitlines(), 1):
            if re.search(r"NOTES\.md|\(NOTES\)|shared/(paper|reference|reviews)|/work/", line):
                bad.append(f"{f.relative_to(ROOT)}:{i}: {line.strip()[:80]}")
    assert not bad, "\n".join(bad)
