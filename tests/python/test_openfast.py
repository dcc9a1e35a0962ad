"""OpenFAST output in: .outb (FileID 1, 2, 3) and .out read with channel names, units and the
int16 scaling undone, checked against openfast-io's reader and the values written; the rotor
torque then drives the gear model, the gear stage and a sweep."""

import sys
from pathlib import Path

import numpy as np
import pytest

import windtrain

sys.path.insert(0, str(Path(__file__).resolve().parent))
from openfast_fixture import write_outb  # noqa: E402


def _channels(nt=401):
    t = np.arange(nt) * 0.005
    rpm = 12.1 + 0.2 * np.sin(2 * np.pi * 0.5 * t)
    torque_knm = 4180.0 + 300.0 * np.sin(2 * np.pi * 0.6 * t)  # NREL 5 MW rated ~4.18 MN m
    return t, {"Wind1VelX": ("m/s", 11.4 + 0.1 * np.cos(t)), "RotSpeed": ("rpm", rpm),
               "RotTorq": ("kN-m", torque_knm), "RotThrust": ("kN", 700.0 + 0 * t)}


@pytest.mark.parametrize("file_id", [1, 2, 3])
def test_outb_matches_openfast_io_and_the_values_written(tmp_path, file_id):
    reader = pytest.importorskip("openfast_io.FAST_output_reader")
    t, ch = _channels()
    p = tmp_path / f"run{file_id}.outb"
    write_outb(p, t, ch, file_id=file_id)
    data, info, _ = reader.load_binary_output(str(p))
    out = windtrain.read_openfast(p)
    assert out.names == info["attribute_names"][1:] == list(ch)
    assert out.units == info["attribute_units"][1:] == ["m/s", "rpm", "kN-m", "kN"]
    # The same file through openfast-io: the same numbers (both undo (p - off) / scl in float64).
    np.testing.assert_allclose(out.time_s, data[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.data, data[:, 1:].T, rtol=1e-12, atol=1e-9)
    # And the values written: int16 packing spreads each channel's range over 65535 levels, so
    # half a level (range / 131070) bounds the error; FileID 3 stores float64 exactly. A constant
    # channel is stored with ColScl = 1 and a float32 offset: about 1e-7 of the value.
    for j, (_, v) in enumerate(ch.values()):
        span = float(np.ptp(v))
        tol = 1e-12 if file_id == 3 else max(span / 131070 * 1.01, 2e-7 * abs(v).max())
        np.testing.assert_allclose(out.data[j], v, rtol=0, atol=tol)
    # FileID 1 packs time in int32 over its range: 1e-9 s resolution over 2 s.
    np.testing.assert_allclose(out.time_s, t, rtol=0, atol=1e-8)


def test_torque_drives_the_gear_model_stage_and_sweep(tmp_path, tiny):
    t, ch = _channels()
    p = tmp_path / "run.outb"
    write_outb(p, t, ch, file_id=3)
    aero = windtrain.read_openfast(p).aero_series()
    # kN-m -> N m, rpm -> power.
    np.testing.assert_allclose(aero.hub_torque_n_m, 1e3 * ch["RotTorq"][1], rtol=1e-15)
    omega = ch["RotSpeed"][1] * 2 * np.pi / 60
    np.testing.assert_allclose(aero.power_w, aero.hub_torque_n_m * omega, rtol=1e-15)
    np.testing.assert_allclose(aero.thrust_n, 7e5)
    # Azimuth from RotSpeed (no Azimuth channel): the trapezoid integral of omega.
    phi = np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t))])
    np.testing.assert_allclose(aero.azimuth_rad, np.mod(phi, 2 * np.pi), atol=1e-12)
    sim = {"duration_s": 1.0, "transient_s": 0.3}
    g = windtrain.GearModel().simulate(aero.torque(), sim, n_threads=1)
    direct = windtrain.GearModel().simulate((t, 1e3 * ch["RotTorq"][1]), sim, n_threads=1)
    np.testing.assert_array_equal(g.ring_planet_force_n, direct.ring_planet_force_n)
    # Planets share the load: the mean sun-planet force of each half-mesh is T_sun / (N r_b cos b)
    # up to the dynamics, so the three planets' means agree to within 1 %.
    mean = g.sun_planet_force_n[:, :, g.time_s >= 0.3].mean(axis=-1)
    assert np.ptp(mean) / mean.mean() < 0.01
    # The gear stage and a gearbox sweep take the same loads.
    gs = windtrain.gear_stage(tiny, aero, n_threads=1)
    sw = windtrain.sweep(tiny, {"gearbox.sun_support_n_per_m": [tiny["gearbox.sun_support_n_per_m"]]},
                         aero=aero, n_threads=1)
    # The sweep's case ran the gear stage on these loads (not the scenario's wind). Its SL is
    # eq. 40 over every integration step, so it bounds eq. 40 over the stage's output samples
    # from above, and exceeds it by less than the sl_i change within one output interval
    # (1e-3 is generous for a smooth torque: the audit saw no visible output-rate bias then).
    st = windtrain.window_stats(gs.time_s, gs.sl_ring_planet[0], transient_s=tiny["simulation.transient_s"])
    got = sw.load_sharing[0]["rp_left"]["global_sl"]
    assert st["global_sl"] <= got <= st["global_sl"] + 1e-3
    with pytest.raises(windtrain.ConfigError, match="aero"):
        windtrain.sweep(tiny, {"wind.mean_speed_m_s": [9.0]}, aero=aero)


def test_text_out_and_errors(tmp_path):
    p = tmp_path / "run.out"
    p.write_text("\nOpenFAST\n\nDescription\n\nTime\tRotSpeed\tLSShftTq\n(s)\t(rpm)\t(kN-m)\n"
                 "0.0\t12.1\t100.0\n0.1\t12.1\t200.0\n0.2\t12.1\t300.0\n")
    out = windtrain.read_openfast(p)
    np.testing.assert_array_equal(out.channel("lsshfttq"), [100.0, 200.0, 300.0])
    np.testing.assert_array_equal(out.aero_series().hub_torque_n_m, [1e5, 2e5, 3e5])
    pd = pytest.importorskip("pandas")
    assert isinstance(out.to_dataframe(), pd.DataFrame)
    bad = tmp_path / "bad.outb"
    bad.write_bytes(b"\x02\x00\x05\x00\x00\x00")
    with pytest.raises(ValueError, match=r"bad.outb: byte 6"):
        windtrain.read_openfast(bad)
    nochan = tmp_path / "p.out"
    nochan.write_text("Time\tGenPwr\n(s)\t(kW)\n0\t1\n1\t2\n")
    with pytest.raises(windtrain.ConfigError, match="RotTorq or LSShftTq"):
        windtrain.read_openfast(nochan).aero_series()
    with pytest.raises(OSError):
        windtrain.read_openfast(tmp_path / "missing.outb")


def test_cli_gear_simulate_torque_from_outb(cli, tmp_path):
    """`windtrain gear simulate --torque-from run.outb` drives the gearbox with the file's torque:
    the same global SL as GearModel.simulate on the same torque from Python (1e-9: the CLI and the
    extension are separate link units, see docs/python.md)."""
    import json

    t, ch = _channels()
    p = tmp_path / "run.outb"
    write_outb(p, t, ch, file_id=1)
    out = tmp_path / "out"
    cli.run("gear", "simulate", "--torque-from", str(p), "--duration-s", "1.0",
            "--transient-s", "0.3", "--out", str(out), "--quiet")
    summary = json.loads((out / "summary.json").read_text())
    aero = windtrain.read_openfast(p).aero_series()
    # The CLI turns the carrier at the record's mean RotSpeed (and says so): the same here.
    rpm = summary["torque_record"]["carrier_speed_rpm"]
    assert summary["torque_record"]["carrier_speed_from"] == "mean of RotSpeed"
    assert rpm == pytest.approx(12.1, abs=0.05)
    g = windtrain.GearModel({"carrier_speed_rpm": rpm}).simulate(
        aero.torque(), {"duration_s": 1.0, "transient_s": 0.3}
    )
    for k, v in g.global_sl.items():
        assert summary["global"][k] == pytest.approx(v, rel=1e-9), k
    bad = cli.run("gear", "simulate", "--torque-from", str(tmp_path / "none.outb"), "--out",
                  str(out), check=False)
    assert bad.returncode != 0 and "none.outb" in bad.stderr
