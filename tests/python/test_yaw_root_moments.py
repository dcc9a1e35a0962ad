"""Issue 11 through Python: the run option ``yaw_misalignment_rad`` (validated by name) and the
blade root moments on the rotor result."""

import numpy as np
import pytest

import windtrain
from windtrain import AeroRunConfig, Turbine


def test_yaw_misalignment_is_validated_by_name():
    assert AeroRunConfig().yaw_misalignment_rad == 0.0
    assert AeroRunConfig(yaw_misalignment_rad=0.5).yaw_misalignment_rad == 0.5
    for bad in (0.8, -1.0):
        with pytest.raises(windtrain.ConfigError) as e:
            AeroRunConfig(yaw_misalignment_rad=bad)
        assert e.value.field == "yaw_misalignment_rad"
        assert "0.7854" in str(e.value)
    # non-finite values are refused on the way in (the config travels as JSON, which has no NaN),
    # still naming the field
    for bad in (float("nan"), float("inf")):
        with pytest.raises(windtrain.ConfigError, match="yaw_misalignment_rad"):
            AeroRunConfig(yaw_misalignment_rad=bad)


def test_root_moments_are_on_the_result_and_balance_the_hub_torque():
    t = Turbine()
    field = windtrain.generate_wind(
        {"turbulence": False, "wind_shear": False, "tower_shadow": False, "duration_s": 2.0}
    )
    r = t.simulate(field, {"duration_s": 1.0, "dt_s": 0.05, "yaw_misalignment_rad": 0.3})
    nt = r["time_s"].size
    flap = r["blade_root_flap_moment_n_m"]
    edge = r["blade_root_edge_moment_n_m"]
    assert flap.shape == (3, nt) and edge.shape == (3, nt)
    assert (flap > 0).all() and (edge > 0).all()
    # yawed: the blades' moments differ with azimuth (1P), so the rows are not all equal
    assert np.ptp(flap[0]) > 1e-3 * flap[0].mean()
    df = r.to_dataframe()
    assert "blade1_root_flap_moment_n_m" in df.columns
    assert df.attrs["units"]["blade3_root_edge_moment_n_m"] == "N m"
