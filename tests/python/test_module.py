"""The Python module's spine: import, version, errors."""

import tomllib
from pathlib import Path

import windtrain


def test_version_matches_the_crate():
    cargo = tomllib.loads((Path(__file__).parents[2] / "Cargo.toml").read_text())
    assert windtrain.__version__ == cargo["workspace"]["package"]["version"]


def test_error_hierarchy():
    assert issubclass(windtrain.ConfigError, ValueError)
    assert issubclass(windtrain.SimulationError, windtrain.WindtrainError)
    assert issubclass(windtrain.CancelledError, windtrain.WindtrainError)


def test_default_scenario_is_a_dict_with_simulation():
    s = windtrain.default_scenario()
    assert s["simulation"]["duration_s"] > 0
