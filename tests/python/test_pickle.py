"""Every public class round-trips through pickle (so Dask and Ray can ship them)."""

import pickle

import numpy as np
import pytest

import windtrain
from windtrain import paper

CONFIGS = [
    windtrain.Scenario,
    windtrain.WindConfig,
    windtrain.TurbineConfig,
    windtrain.AeroRunConfig,
    windtrain.GearboxConfig,
    windtrain.GearSimConfig,
]


@pytest.mark.parametrize("cls", CONFIGS)
def test_config_classes(cls):
    c = cls()
    assert pickle.loads(pickle.dumps(c)) == c
    assert cls.from_dict(c.to_dict()) == c
    assert cls.from_toml_str(c.to_toml()) == c
    assert eval(repr(c), {cls.__name__: cls}) == c


def test_results_and_models(tiny):
    run = windtrain.run_scenario(tiny)
    back = pickle.loads(pickle.dumps(run))
    assert back.load_sharing == run.load_sharing
    np.testing.assert_array_equal(back.gear.sl_ring_planet, run.gear.sl_ring_planet)
    assert back.scenario == run.scenario
    sw = windtrain.sweep(tiny, {"gearbox.planet_support_n_per_m": [1e8]})
    assert pickle.loads(pickle.dumps(sw)).load_sharing == sw.load_sharing
    for obj in (windtrain.Turbine(), windtrain.GearModel()):
        assert repr(pickle.loads(pickle.dumps(obj))) == repr(obj)


def test_effect_runs(tiny):
    e = paper.effect_runs(tiny, n_threads=2)
    back = pickle.loads(pickle.dumps(e))
    assert back["all"].load_sharing == e["all"].load_sharing


def test_exceptions():
    for exc in (windtrain.ConfigError("x"), windtrain.SimulationError("y"), windtrain.CancelledError("z")):
        back = pickle.loads(pickle.dumps(exc))
        assert type(back) is type(exc) and str(back) == str(exc)
