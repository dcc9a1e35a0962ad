"""TurbSim .bts files: written here, read by openfast-io, read back here."""

import pickle

import numpy as np
import pytest

import windtrain


@pytest.fixture(scope="module")
def field():
    return windtrain.generate_wind({"duration_s": 5.0, "grid_ny": 8, "grid_nz": 6, "seed": 3})


def _quantum(u):
    # int16 storage: one level is (max - min) / 65535 per component; rounding is half a level.
    return (u.max(axis=(1, 2, 3)) - u.min(axis=(1, 2, 3))) / 65535.0


@pytest.mark.interop
def test_bts_written_here_opens_in_openfast_io(field, tmp_path):
    tsf = pytest.importorskip("openfast_io.turbsim_file", reason="openfast-io is in the test extra")
    p = tmp_path / "field.bts"
    field.write_bts(p)
    ts = tsf.TurbSimFile(str(p))
    u = field.u
    assert ts["u"].shape == u.shape  # (3, nt, ny, nz) both
    np.testing.assert_allclose(ts["y"], field.y, atol=1e-4)  # float32 header dy
    np.testing.assert_allclose(ts["z"], field.z, atol=1e-4)
    tol = _quantum(u)[:, None, None, None] * 0.5 + 1e-5  # half a level, plus float32 slope
    assert (np.abs(ts["u"] - u) <= tol).all()


def test_bts_round_trip_here(field, tmp_path):
    p = tmp_path / "field.bts"
    field.write_bts(p, periodic=False)
    b = windtrain.read_bts(p)
    assert b.file_id == 7 and b.shape == field.shape
    tol = _quantum(field.u)[:, None, None, None] * 0.5 + 1e-5
    assert (np.abs(b.u - field.u) <= tol).all()
    assert not b.u.flags.writeable
    back = pickle.loads(pickle.dumps(b))
    np.testing.assert_array_equal(back.u, b.u)
    # A read field drives the rotor like a generated one.
    r = windtrain.Turbine().simulate(b, {"duration_s": 0.5, "dt_s": 0.05})
    assert np.isfinite(r["hub_torque_n_m"]).all()
    pytest.importorskip("xarray")
    assert b.to_xarray()["u"].dims == ("time", "y", "z")


def test_other_formats_and_bad_files(field, tmp_path):
    assert field.write(tmp_path / "f.npz") == "npz"
    d = np.load(tmp_path / "f.npz")
    assert len(d.files) > 0
    bad = tmp_path / "bad.bts"
    bad.write_bytes(b"\x07\x00short")
    with pytest.raises(windtrain.ConfigError, match="bts"):
        windtrain.read_bts(bad)
    with pytest.raises(OSError):
        windtrain.read_bts(tmp_path / "missing.bts")
