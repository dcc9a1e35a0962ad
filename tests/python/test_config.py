"""Configuration classes: construction, validation messages, dict/TOML round trips, pickling."""

import copy
import json
import pickle

import pytest

import windtrain
from windtrain import Scenario

CONFIG_CLASSES = [
    Scenario,
    windtrain.WindConfig,
    windtrain.TurbineConfig,
    windtrain.AeroRunConfig,
    windtrain.GearboxConfig,
    windtrain.GearSimConfig,
]


@pytest.mark.parametrize("cls", CONFIG_CLASSES)
def test_defaults_round_trip_through_dict_toml_and_pickle(cls):
    c = cls()
    assert cls.from_dict(c.to_dict()) == c
    assert cls.from_toml_str(c.to_toml()) == c
    assert pickle.loads(pickle.dumps(c)) == c
    assert copy.deepcopy(c) == c
    assert eval(repr(c), {cls.__name__: cls}) == c
    assert hash(cls()) == hash(c)
    assert set(cls.fields) == set(c.to_dict())


def test_keyword_overrides_merge_nested_sections():
    s = Scenario(simulation={"seed": 7})
    assert s["simulation.seed"] == 7
    assert s.simulation["duration_s"] == Scenario()["simulation.duration_s"]
    assert s != Scenario()
    assert repr(s) == "Scenario(simulation={'seed': 7})"
    assert eval(repr(s), {"Scenario": Scenario}) == s
    r = s.replace(simulation={"duration_s": 8.0})
    assert (r["simulation.seed"], r["simulation.duration_s"]) == (7, 8.0)
    assert pickle.loads(pickle.dumps(r)) == r


def test_out_of_range_names_field_value_and_range():
    with pytest.raises(windtrain.ConfigError) as e:
        Scenario(simulation={"duration_s": -1.0})
    assert e.value.field == "simulation.duration_s"
    assert "simulation.duration_s = -1" in str(e.value)
    assert isinstance(e.value, ValueError)


def test_misspelt_field_is_named_with_suggestions():
    with pytest.raises(windtrain.ConfigError, match="simulaton") as e:
        Scenario(simulaton={"seed": 1})
    assert "simulation" in str(e.value)
    with pytest.raises(windtrain.ConfigError, match="simulation.sed"):
        Scenario.from_dict({"simulation": {"sed": 1}})


def test_wrong_type_is_a_config_error():
    with pytest.raises(windtrain.ConfigError, match="simulation.seed"):
        Scenario(simulation={"seed": "abc"})


def test_from_toml_file_with_overrides(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text("[simulation]\nseed = 11\n")
    s = Scenario.from_toml(f, overrides=["simulation.duration_s=9"])
    assert (s["simulation.seed"], s["simulation.duration_s"]) == (11, 9.0)
    with pytest.raises(windtrain.ConfigError, match="cannot read"):
        Scenario.from_toml(tmp_path / "missing.toml")


def test_missing_attribute_and_key():
    s = Scenario()
    with pytest.raises(AttributeError):
        s.nonexistent  # noqa: B018
    with pytest.raises(KeyError):
        s["simulation.nonexistent"]


def test_exceptions_pickle_with_their_field():
    with pytest.raises(windtrain.ConfigError) as e:
        Scenario(simulation={"duration_s": -1.0})
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is windtrain.ConfigError
    assert str(back) == str(e.value)
    assert back.field == "simulation.duration_s"


def test_effective_scenario_equals_the_cli(cli):
    p = cli.run("config", "--print", "--syntax", "json", "--set", "simulation.seed=7")
    assert Scenario(simulation={"seed": 7}).to_dict() == json.loads(p.stdout)


def test_validation_message_is_the_cli_message(cli):
    p = cli.run("config", "--set", "simulation.duration_s=-1", check=False)
    assert p.returncode == 2
    with pytest.raises(windtrain.ConfigError) as e:
        Scenario(simulation={"duration_s": -1})
    assert p.stderr.strip() == f"windtrain: error: {e.value}"
