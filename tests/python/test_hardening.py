"""Issue 12, the Python side: inputs that used to crash the interpreter, pickles of file-based
turbines on a machine without the files, and output folders that record what wrote them."""

import json
import os
import pickle
import shutil
import tomllib

import numpy as np
import pytest

import windtrain
from windtrain import _windtrain as native

MANIFEST = ".windtrain-output.json"


# ---- deep, self-referential and huge configuration values -----------------------------------


def _self_referential():
    d = {}
    d["wind"] = d
    return d


def _deep(n):
    d = {}
    x = d
    for _ in range(n):
        x["wind"] = {}
        x = x["wind"]
    return d


def _list_in_itself():
    lst = []
    lst.append(lst)
    return {"gearbox": {"planet_angles_deg": lst}}


@pytest.mark.parametrize(
    "make",
    [_self_referential, lambda: _deep(100_000), _list_in_itself],
    ids=["self-referential", "1e5-deep", "list-in-itself"],
)
def test_deep_or_cyclic_dicts_are_a_value_error_naming_the_argument(make):
    d = make()
    # Before: a stack overflow (SIGSEGV) in the conversion. The bound is 64 levels.
    with pytest.raises(ValueError, match=r"^d: nested more than 64 levels") as e:
        windtrain.Scenario.from_dict(d)
    assert e.value.field == "d"
    # The same bound on every door a dict comes through: keyword arguments, function arguments.
    with pytest.raises(ValueError, match="nested more than 64 levels"):
        windtrain.Scenario(**d)
    with pytest.raises(ValueError, match=r"^scenario: nested"):
        native.run_scenario(d)


def test_huge_lists_and_arrays_are_refused_before_conversion():
    with pytest.raises(ValueError, match=r"more than 1000000 values") as e:
        windtrain.GearboxConfig(planet_angles_deg=[0.0] * 1_000_001)
    assert e.value.field == "keyword arguments"
    # An array is refused by its size, before numpy turns it into Python objects.
    with pytest.raises(ValueError, match=r"more than 1000000 values"):
        windtrain.GearboxConfig(planet_angles_deg=np.zeros(10**7))
    # Ordinary numpy values still work (numpy scalars and arrays are accepted).
    g = windtrain.GearboxConfig(planet_angles_deg=np.array([0.0, 120.0, 240.0]))
    assert list(g.planet_angles_deg) == [0.0, 120.0, 240.0]


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf"), np.float32("nan")])
def test_non_finite_numbers_are_named_not_invalid_type_null(bad):
    with pytest.raises(windtrain.ConfigError, match=r"^mean_speed_m_s = .* is not a finite") as e:
        windtrain.WindConfig(mean_speed_m_s=bad)
    assert e.value.field == "mean_speed_m_s"
    with pytest.raises(windtrain.ConfigError, match=r"^wind.mean_speed_m_s = ") as e:
        windtrain.Scenario.from_dict({"wind": {"mean_speed_m_s": bad}})
    assert e.value.field == "wind.mean_speed_m_s"


def test_serde_errors_name_the_field_without_the_dict_prefix():
    with pytest.raises(windtrain.ConfigError) as e:
        windtrain.WindConfig(spectrum="kolmogorov")
    assert str(e.value).startswith("spectrum: unknown variant `kolmogorov`"), str(e.value)
    assert e.value.field == "spectrum"
    with pytest.raises(windtrain.ConfigError) as e:
        windtrain.Scenario.from_dict({"wind": {"grid_ny": "32"}})
    assert e.value.field == "wind.grid_ny" and "dict:" not in str(e.value)


def test_enum_values_are_read_as_the_cli_reads_them():
    # Issue 24: one rule for both front ends (windtrain_core::config): enum values only in their
    # documented spelling, the turbulence_class shortcut in any case. The CLI side of the same
    # table is windtrain-core's file_and_dict_accept_the_same_spellings.
    for bad in [{"spectrum": "IEC"}, {"coherence": "Paper_Davenport"},
                {"turbulence_level": {"kind": "IEC-Class", "class": "B"}}]:
        with pytest.raises(windtrain.ConfigError, match="unknown variant"):
            windtrain.WindConfig(**bad)
    assert windtrain.WindConfig(spectrum="iec").spectrum == "iec"
    s = windtrain.Scenario.from_dict({"wind": {"turbulence_class": "b"}})
    assert s.wind["turbulence_level"] == {"kind": "iec-class", "class": "B"}
    with pytest.raises(windtrain.ConfigError, match=r"expected `paper` or `iec`"):
        windtrain.WindConfig(spectrum="iec3")


def test_a_toml_file_and_the_same_dict_accept_the_same_spellings(tmp_path):
    lines = ['spectrum = "iec"', 'spectrum = "IEC"', 'turbulence_class = "c"', 'turbulence_class = "D"',
             'turbulence_level = {kind = "iec-class", class = "A"}',
             'turbulence_level = {kind = "Iec_Class", class = "A"}']
    for line in lines:
        f = tmp_path / "s.toml"
        f.write_text(f"[wind]\n{line}\n")
        d = {"wind": tomllib.loads(f"{line}\n")}
        got = []
        for load in (lambda: windtrain.Scenario.from_toml(f), lambda: windtrain.Scenario.from_dict(d)):
            try:
                got.append(load().to_dict())
            except windtrain.ConfigError as e:
                got.append(("error", e.field))
        assert got[0] == got[1], line


def test_an_unknown_turbine_name_lists_the_built_ins():
    with pytest.raises(windtrain.ConfigError, match=r'did you mean "nrel5mw"') as e:
        windtrain.Turbine({"kind": "NREL5MW"})
    assert e.value.field == "kind"
    with pytest.raises(windtrain.ConfigError, match=r'"paper", "nrel5mw" or the path'):
        windtrain.Turbine({"kind": "iea15mw"})
    # A missing file stays a file-system error.
    with pytest.raises(OSError):
        windtrain.Turbine({"kind": "missing/deck.fst"})


# ---- pickles of file-based turbines -----------------------------------------------------------


def _short_field():
    return windtrain.generate_wind(
        {"grid_ny": 8, "grid_nz": 8, "duration_s": 2.0, "grid_width_m": 160.0, "grid_height_m": 160.0}
    )


def _assert_same_run(a, b, field):
    run = {"duration_s": 1.0}
    ra, rb = a.simulate(field, run), b.simulate(field, run)
    for k in ("hub_torque_n_m", "rotor_thrust_n", "blade_torque_n_m", "power_w"):
        np.testing.assert_array_equal(getattr(ra, k), getattr(rb, k), err_msg=k)


def test_a_pickled_openfast_turbine_unpickles_without_its_files(root, tmp_path, monkeypatch):
    deck = tmp_path / "deck"
    shutil.copytree(root / "data" / "turbines" / "nrel5mw", deck)
    t = windtrain.Turbine({"kind": str(deck / "NREL-5MW.fst"), "rotor_speed_rpm": 11.0})
    blob = pickle.dumps(t)
    overrides = t.overrides
    # The worker has no files: the deck is gone and the working directory is elsewhere.
    shutil.rmtree(deck)
    monkeypatch.chdir(tmp_path)
    back = pickle.loads(blob)
    assert repr(back) == repr(t) and back.overrides == overrides
    assert back.config == t.config
    # Issue 24: the state is windtrain_aero::Turbine's serde form, every field kept bit for bit
    # (the deck's torsional drivetrain included, which the bindings' own format dropped): the
    # unpickled turbine pickles to the same bytes.
    assert pickle.dumps(back) == blob
    shaft = {"torsional_stiffness_n_m_per_rad": 8.67637e8 / 3, "torsional_damping_n_m_s_per_rad": 6.215e6}
    deck2 = tmp_path / "deck2"
    shutil.copytree(root / "data" / "turbines" / "nrel5mw", deck2)
    t2 = windtrain.Turbine({"kind": str(deck2 / "NREL-5MW.fst"), "drivetrain": shaft})
    blob2 = pickle.dumps(t2)
    shutil.rmtree(deck2)
    state = json.loads(t2.__reduce__()[1][0])
    kept = state["turbine"]["drivetrain"]
    assert kept["torsional_stiffness_n_m_per_rad"] == shaft["torsional_stiffness_n_m_per_rad"]
    assert pickle.dumps(pickle.loads(blob2)) == blob2
    _assert_same_run(t, back, _short_field())


def test_a_pickled_turbine_toml_carries_its_polars(root, tmp_path):
    d = tmp_path / "tt"
    d.mkdir()
    names = ["naca63421.csv", "naca63418.csv", "naca63415.csv"]
    for n in names:
        shutil.copy(root / "data" / "turbines" / "paper" / n, d / n)
    r = [3.0 + 35.0 * i / 11 for i in range(12)]
    (d / "t.toml").write_text(
        'name = "rel"\nn_blades = 3\nhub_radius_m = 1.5\ntip_radius_m = 38.75\n'
        'hub_height_m = 83.0\noverhang_m = 3.3\nrotor_speed_rpm = 11.0\n'
        f"polar_files = {json.dumps(names)}\n"
        f"r_m = {r}\nchord_m = {[3.0 - 2.0 * i / 11 for i in range(12)]}\n"
        f"twist_deg = {[10.0 - 10.0 * i / 11 for i in range(12)]}\n"
        f"polar = {[0] * 4 + [1] * 4 + [2] * 4}\n"
    )
    t = windtrain.Turbine({"kind": str(d / "t.toml")})
    blob = pickle.dumps(t)
    # An edit after pickling does not leak into the pickle, and a deleted file is not needed.
    (d / names[0]).write_text("garbage\n")
    (d / names[1]).unlink()
    back = pickle.loads(blob)
    _assert_same_run(t, back, _short_field())
    p = back.steady_point(9.0)
    assert p.cp == t.steady_point(9.0).cp


def test_a_crafted_turbine_pickle_is_a_config_error():
    state = json.dumps({"config": {"kind": "x.toml"}, "turbine": {"name": "x"}}).encode()
    with pytest.raises(windtrain.ConfigError, match="pickle state"):
        windtrain.Turbine._from_state(state)
    good = json.loads(windtrain.Turbine({"kind": "nrel5mw"}).__reduce__()[1][0])
    assert good["kind"] == "nrel5mw"  # built-in turbines pickle as their configuration only


# ---- output folders ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def runs(tiny):
    a = windtrain.run_scenario(tiny, n_threads=1)
    b = windtrain.run_scenario(tiny.replace(simulation={"seed": 99}), n_threads=1)
    return a, b


def _record(folder):
    return json.loads((folder / MANIFEST).read_text())


def test_run_write_records_the_run_and_refuses_another_scenario(runs, tmp_path):
    a, b = runs
    out = tmp_path / "run"
    a.write(out)
    rec = _record(out)
    assert rec["kind"] == "run" and rec["complete"] and "gear.csv" in rec["files"]
    assert not (out / ".windtrain-output.lock").exists()
    a.write(out)  # the same run again: fine
    with pytest.raises(ValueError, match=r"holds a run result of scenario") as e:
        b.write(out)
    assert str(out) in str(e.value) and "overwrite=True" in str(e.value)
    b.write(out, overwrite=True)
    assert _record(out)["scenario_hash"] != rec["scenario_hash"]


def test_the_python_record_is_the_cli_record(runs, tmp_path, cli):
    a, _ = runs
    out = tmp_path / "cli"
    scn = tmp_path / "s.toml"
    scn.write_text(a.scenario.to_toml())
    cli.run("run", str(scn), "--out", str(out), "--quiet")
    # The same scenario written from Python is the same result (same kind, same hash) ...
    cli_rec = _record(out)
    a.write(out)
    assert (_record(out)["kind"], _record(out)["scenario_hash"]) == (
        cli_rec["kind"],
        cli_rec["scenario_hash"],
    )
    # ... and a sweep into it is refused, as the CLI refuses it.
    with pytest.raises(ValueError, match="holds a run result"):
        windtrain.sweep(a.scenario, {"gearbox.planet_support_n_per_m": [1e8]}, out=out)


def test_sweep_paper_and_campaign_folders_refuse_other_kinds(runs, tiny, tmp_path):
    a, _ = runs
    sw = tmp_path / "sweep"
    windtrain.sweep(tiny, {"gearbox.planet_support_n_per_m": [1e8]}, out=sw, n_threads=1)
    assert _record(sw)["kind"] == "sweep"
    assert any(f.startswith("cases/") for f in _record(sw)["files"])
    # Resuming the same sweep is the same result; another axis is another sweep.
    windtrain.sweep(tiny, {"gearbox.planet_support_n_per_m": [1e8]}, out=sw, resume=True)
    with pytest.raises(ValueError, match="holds a sweep result"):
        windtrain.sweep(tiny, {"gearbox.planet_support_n_per_m": [2e8]}, out=sw)
    with pytest.raises(ValueError, match="holds a sweep result"):
        a.write(sw)
    with pytest.raises(ValueError, match="holds a sweep result"):
        windtrain.paper.report(tiny, only="revolution", out=sw)
    with pytest.raises(ValueError, match="holds a sweep result"):
        windtrain.campaign({}, out=sw)  # refused before any work
    with pytest.raises(ValueError, match="holds a sweep result"):
        _short_field().write(sw)  # a HAWC2 folder
    windtrain.sweep(tiny, {"gearbox.planet_support_n_per_m": [2e8]}, out=sw, overwrite=True)


def test_paper_report_records_its_folder(tiny, tmp_path):
    out = tmp_path / "paper"
    r = windtrain.paper.report(tiny, only="revolution", out=out, n_threads=1)
    rec = _record(out)
    assert rec["kind"] == "paper" and "report.html" in rec["files"]
    r.write(out)  # the report's own writer: the same kind and scenario
    with pytest.raises(ValueError, match="holds a paper result"):
        windtrain.sweep(tiny, {"gearbox.planet_support_n_per_m": [1e8]}, out=out)
    other = tmp_path / "other"
    windtrain.sweep(tiny, {"gearbox.planet_support_n_per_m": [1e8]}, out=other)
    with pytest.raises(ValueError, match="holds a sweep result"):
        r.write(other)
    r.write(other, overwrite=True)
    assert _record(other)["kind"] == "paper"
    # The earlier sweep's case files, not written again, were removed as stale.
    assert not any((other / "cases").glob("*.json"))


def test_single_file_writers_keep_off_a_recorded_result(runs, tmp_path):
    a, _ = runs
    out = tmp_path / "run"
    files = a.write(out)
    assert any(f.endswith("scenario.toml") for f in files)
    f = _short_field()
    f.write(out / "extra.bts")  # a new file beside the run: fine
    f.write_bts(out / "extra2.bts")
    with pytest.raises(ValueError, match=r"scenario.toml is one of its files"):
        windtrain._windtrain._check_output_file(str(out / "scenario.toml"), "calibrated scenario")
    with pytest.raises(ValueError, match=r"rotor.csv is one of its files"):
        f.write_bts(out / "rotor.csv")
    # overwrite=True replaces it and takes it off the run's record.
    f.write_bts(out / "rotor.csv", overwrite=True)
    assert "rotor.csv" not in _record(out)["files"]
    # A HAWC2 folder is a recorded folder of its own.
    h = tmp_path / "hawc"
    assert f.write(h) == "hawc2"
    assert _record(h)["kind"] == "wind" and sorted(_record(h)["files"])[0] == "u.bin"
    with pytest.raises(ValueError, match="holds a wind result"):
        a.write(h)


def test_a_folder_locked_by_a_live_run_is_refused(runs, tmp_path):
    a, _ = runs
    out = tmp_path / "locked"
    out.mkdir()
    # A lock held by a live process (this one, as a concurrent writer would hold it).
    (out / ".windtrain-output.lock").write_text(str(os.getpid()))
    with pytest.raises(ValueError, match="being written by another windtrain run"):
        a.write(out)
    with pytest.raises(ValueError, match="being written by another windtrain run"):
        _short_field().write_bts(out / "w.bts")


def test_a_pickled_bts_field_is_exact(tmp_path):
    # The review's PW29: re-encoding the decoded float32 values as int16 levels changed a third
    # of them (by up to 2e-6 m/s); the pickle now carries the values themselves.
    p = tmp_path / "w.bts"
    _short_field().write_bts(p)
    b = windtrain.read_bts(p)
    back = pickle.loads(pickle.dumps(b))
    np.testing.assert_array_equal(back.u, b.u)
    assert repr(back) == repr(b)
    state = b.__reduce__()[1][0]
    with pytest.raises(windtrain.ConfigError, match="does not fit the header"):
        windtrain.BtsField._from_state(state[:-4])
