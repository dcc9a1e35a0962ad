"""The public surface: every exported name is documented, every property of every class answers."""

import inspect

import pytest

import windtrain


def test_every_public_name_has_a_docstring():
    missing = [n for n in windtrain.__all__ if n != "__version__" and not inspect.getdoc(getattr(windtrain, n))]
    assert missing == []


def _instances():
    field = windtrain.generate_wind({"duration_s": 2.0, "grid_ny": 6, "grid_nz": 6})
    return [
        field,
        windtrain.Turbine(),
        windtrain.GearModel(),
        windtrain.Scenario(),
        windtrain.WindConfig(),
    ]


@pytest.mark.parametrize("obj", _instances(), ids=lambda o: type(o).__name__)
def test_every_property_answers(obj, tmp_path):
    cls = type(obj)
    props = [n for n, v in inspect.getmembers(cls) if isinstance(v, property) or type(v).__name__ == "getset_descriptor"]
    for name in props:
        if name.startswith("_"):
            continue
        getattr(obj, name)  # must not raise
    assert repr(obj)
    if isinstance(obj, windtrain.WindField):
        obj.write_bts(tmp_path / "f.bts")
        b = windtrain.read_bts(tmp_path / "f.bts")
        for name in ("shape", "y", "z", "t", "dt_s", "hub_mean_speed_m_s", "hub_height_m", "file_id", "description", "u"):
            getattr(b, name)
        assert "BtsField(" in repr(b)
        assert b.velocity(0.0, b.hub_height_m, 0.5).shape == (3,)
