"""The rotor stage through Python: steady points, Cp tables, time marching through a field."""

import pickle

import numpy as np
import pytest

import windtrain
from windtrain import Turbine, TurbineConfig


@pytest.fixture(scope="module")
def turbine():
    return Turbine()


def test_steady_point_obeys_the_definitions_of_cp_ct_and_power(turbine):
    v = 11.0
    sp = turbine.steady_point(v)
    rho = turbine.config.rho_kg_m3
    area = np.pi * turbine.rotor_radius_m**2
    omega = turbine.rotor_speed_rpm * 2 * np.pi / 60
    # P = Q omega, Cp = P / (rho A V^3 / 2), Ct = T / (rho A V^2 / 2), TSR = omega R / V:
    # identities, so equal to rounding (1e-9 relative).
    assert sp["power_w"] == pytest.approx(sp["torque_n_m"] * omega, rel=1e-9)
    assert sp["cp"] == pytest.approx(sp["power_w"] / (0.5 * rho * area * v**3), rel=1e-6)
    assert sp["ct"] == pytest.approx(sp["thrust_n"] / (0.5 * rho * area * v**2), rel=1e-6)
    assert sp["tsr"] == pytest.approx(omega * turbine.rotor_radius_m / v, rel=1e-9)
    # Betz: no rotor extracts more than 16/27.
    assert 0 < sp["cp"] < 16 / 27


def test_tsr_and_rpm_give_the_same_point(turbine):
    a = turbine.steady_point(9.0, rotor_speed_rpm=12.0)
    b = turbine.steady_point(9.0, tsr=a["tsr"])
    assert b["cp"] == pytest.approx(a["cp"], rel=1e-9)
    with pytest.raises(windtrain.ConfigError, match="not both"):
        turbine.steady_point(9.0, rotor_speed_rpm=12.0, tsr=5.0)
    with pytest.raises(windtrain.ConfigError):
        turbine.steady_point(-1.0)


def test_performance_table_matches_steady_points(turbine):
    tsr = np.array([4.0, 6.0, 8.0])
    pitch = np.array([0.0, 2.0])
    t = turbine.performance_table(tsr, pitch, wind_speed_m_s=10.0, n_threads=2)
    assert t["cp"].shape == (3, 2)
    sp = turbine.steady_point(10.0, tsr=6.0, pitch_deg=2.0)
    # Same solver on the same point through two entry points: equal to rounding.
    assert t["cp"][1, 1] == pytest.approx(sp["cp"], rel=1e-9)
    assert "Rotor performance tables" in t["rosco_text"]  # ROSCO Cp_Ct_Cq.txt header
    with pytest.raises(windtrain.ConfigError, match="tsr"):
        turbine.performance_table([], [0.0])


def test_time_marching_in_steady_uniform_wind_is_the_steady_point(turbine):
    field = windtrain.generate_wind(
        {"turbulence": False, "wind_shear": False, "tower_shadow": False, "duration_s": 2.0}
    )
    r = turbine.simulate(field, {"duration_s": 1.0, "dt_s": 0.05})
    sp = turbine.steady_point(field.hub_mean_speed_m_s)
    # Uniform steady inflow without dynamic inflow: every step solves the steady problem.
    np.testing.assert_allclose(r["hub_torque_n_m"], sp["torque_n_m"], rtol=1e-6)
    assert r["blade_torque_n_m"].shape == (3, r["time_s"].size)


def test_turbine_pickles_and_reports_bad_config(turbine):
    back = pickle.loads(pickle.dumps(turbine))
    assert back.config == turbine.config
    assert back.steady_point(11.0)["cp"] == turbine.steady_point(11.0)["cp"]
    with pytest.raises(windtrain.ConfigError) as e:
        Turbine(TurbineConfig(rotor_speed_rpm=500.0))
    assert e.value.field == "rotor_speed_rpm"
    assert Turbine({"kind": "nrel5mw"}).n_blades == 3
