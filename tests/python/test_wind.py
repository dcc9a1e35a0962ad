"""The wind stage through Python: arrays, coordinates, zero-copy views, queries, xarray, pickle."""

import pickle

import numpy as np
import pytest

import windtrain
from windtrain import WindConfig, generate_wind

SMALL = {"duration_s": 6.0, "grid_ny": 8, "grid_nz": 10}


@pytest.fixture(scope="module")
def field():
    return generate_wind(SMALL, n_threads=2)


def test_shapes_and_coordinates_follow_turbsimfile(field):
    nt = round(SMALL["duration_s"] / WindConfig()["dt_s"])
    assert field.shape == (3, nt, 8, 10)
    assert field.u.shape == field.shape and field.u.dtype == np.float32
    assert field.fluctuations.shape == field.shape
    assert field.y.shape == (8,) and field.z.shape == (10,) and field.t.shape == (nt,)
    np.testing.assert_allclose(np.diff(field.t), field.dt_s)
    # The grid is centred on the rotor axis laterally and on the hub vertically (config docs).
    cfg = field.config
    assert field.y.mean() == pytest.approx(0.0, abs=1e-12)
    assert field.z.mean() == pytest.approx(cfg.hub_height_m)
    assert field.y[-1] - field.y[0] == pytest.approx(cfg.grid_width_m)


def test_fluctuations_are_a_read_only_view_without_copy(field):
    a, b = field.fluctuations, field.fluctuations
    assert np.shares_memory(a, b), "two accesses must view the same Rust buffer"
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0, 0, 0] = 1.0
    del field  # the array keeps the field alive through its base object
    assert np.isfinite(a).all()


def test_total_velocity_is_fluctuation_plus_sheared_mean(field):
    # u = u' + U (z / z_hub)^alpha with the power law (eq. 31), independently of the wind crate.
    cfg = field.config
    expected_mean = cfg.mean_speed_m_s * (field.z / cfg.hub_height_m) ** cfg.shear_exponent
    u_minus_fluct = field.u[0] - field.fluctuations[0]
    # float32 storage: 1e-5 relative is ~ 2 ulp at 11 m/s.
    np.testing.assert_allclose(u_minus_fluct, np.broadcast_to(expected_mean, u_minus_fluct.shape), rtol=1e-5)
    np.testing.assert_array_equal(field.u[1:], field.fluctuations[1:])


def test_point_queries_match_the_grid_at_nodes(field):
    k, i, j = 7, 3, 4
    v = field.velocity(field.y[i], field.z[j], field.t[k])
    grid = field.velocity_grid(tower_shadow=True)[:, k, i, j]
    # Two code paths (interpolation at a node vs node totals); float32 node storage: 1e-5.
    np.testing.assert_allclose(v, grid, rtol=1e-5, atol=1e-5)
    # Broadcasting: (2,) x scalar x (3, 1) -> (3, 2, 3)
    out = field.velocity(np.array([0.0, 1.0]), 83.0, np.array([[0.0], [0.5], [1.0]]))
    assert out.shape == (3, 2, 3)
    # Read-only inputs are accepted (Ray hands out immutable arrays).
    y = np.zeros(4)
    y.setflags(write=False)
    assert field.velocity(y, 83.0, 0.0).shape == (4, 3)


def test_same_seed_same_bits_on_any_thread_count(field):
    one = generate_wind(SMALL, n_threads=1)
    np.testing.assert_array_equal(one.fluctuations, field.fluctuations)
    other = generate_wind({**SMALL, "seed": 2}, n_threads=2)
    assert not np.array_equal(other.fluctuations, field.fluctuations)


def test_pickle_regenerates_the_same_field(field):
    back = pickle.loads(pickle.dumps(field))
    np.testing.assert_array_equal(back.fluctuations, field.fluctuations)
    assert back.config == field.config


def test_to_xarray_has_dims_coords_and_units(field):
    pytest.importorskip("xarray")
    ds = field.to_xarray()
    assert ds["u"].dims == ("time", "y", "z")
    assert ds["u"].attrs["units"] == "m/s"
    assert ds["y"].attrs["units"] == "m"
    np.testing.assert_array_equal(ds["w"].values, field.u[2])


def test_statistics_and_report(field):
    hs = field.hub_statistics()
    assert hs["mean_m_s"].shape == (3,)
    assert field.report["path"] in {"none", "diagonal", "kronecker", "circulant", "dense"}
    assert "WindField(" in repr(field)


def test_bad_wind_config_names_the_field():
    with pytest.raises(windtrain.ConfigError) as e:
        generate_wind({"grid_ny": 0})
    assert "grid_ny" in str(e.value)
    with pytest.raises(windtrain.ConfigError) as e:
        generate_wind({"mean_speed_m_s": -3.0})
    assert e.value.field == "mean_speed_m_s"
    with pytest.raises(windtrain.ConfigError, match="config"):
        generate_wind(42)  # type: ignore[arg-type]


def test_from_arrays_round_trip_gives_the_same_velocity(field):
    # A field rebuilt from its own config and fluctuations must answer every query exactly like the
    # original: same float32 data, same grid and the same analytic mean flow (eqs. 30-31, 34-36).
    g = windtrain.WindField.from_arrays(field.config, np.array(field.fluctuations, dtype=np.float64))
    assert g.report["path"] == "user"
    assert g.shape == field.shape
    y = np.array([0.0, -13.7, 21.2, 39.0])
    z = np.array([83.0, 70.4, 99.9, 60.0])
    t = np.array([0.0, 1.35, 4.05, 5.9])
    np.testing.assert_array_equal(g.velocity(y, z, t), field.velocity(y, z, t))
    # Pickle keeps the user's arrays (it cannot regenerate them from the config).
    h = pickle.loads(pickle.dumps(g))
    np.testing.assert_array_equal(h.fluctuations, g.fluctuations)


def test_from_arrays_names_the_bad_argument(field):
    good = np.asarray(field.fluctuations)
    with pytest.raises(ValueError, match="fluctuations"):
        windtrain.WindField.from_arrays(field.config, good[:, :-1])
    bad = good.copy()
    bad[2, 3, 1, 4] = np.nan
    with pytest.raises(ValueError, match="fluctuations"):
        windtrain.WindField.from_arrays(field.config, bad)
