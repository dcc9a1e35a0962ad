"""Property tests over the configuration space (hypothesis; issue 12).

Dicts of overrides are drawn over a cross-section of every stage's fields, with values inside,
at the edges of and outside their ranges, non-finite numbers, wrong types and misspelt enum
values. The properties:

- a dict that does not validate raises ``ConfigError`` (a ``ValueError``) whose ``.field``
  names fields of the scenario (never a crash, never an unnamed error);
- a dict that validates runs a short case (a 8 x 8 wind grid, at most 2 s) to the end with
  finite load sharing, or stops with a ``ConfigError`` / ``SimulationError`` that names its
  reason (a cross-stage check, e.g. a gear step count over its bound), never an internal error.

The runs are derandomised (the same examples on every CI run) and bounded in number (15 runs,
300 validations) so that the file costs well under 30 s on the CI machine.
"""

import math

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, event, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import windtrain  # noqa: E402


def _keys(tree, out):
    if isinstance(tree, dict):
        for k, v in tree.items():
            out.add(k)
            _keys(v, out)
    return out


# Every field name of the scenario, at any depth, plus the shortcut keys the Python layer reads
# and `torque`, the driving torque a run's gear stage names when it carries no net load.
FIELDS = _keys(windtrain.default_scenario(), set()) | {"turbulence_class", "kind", "class", "torque"}

NONFINITE = st.sampled_from([math.nan, math.inf, -math.inf])
WRONG = st.sampled_from(["abc", None, [1.0], {"x": 1}])


def number(ok_lo, ok_hi, lo, hi):
    """A float of the field's working range [ok_lo, ok_hi] (valid) or, for `anything`, of the
    wider [lo, hi] around it, a non-finite number or a wrong type."""
    good = st.floats(ok_lo, ok_hi, allow_nan=False)
    return good, st.one_of(good, st.floats(lo, hi, allow_nan=False), NONFINITE, WRONG)


def integer(ok_lo, ok_hi, lo, hi):
    good = st.integers(ok_lo, ok_hi)
    return good, st.one_of(good, st.integers(lo, hi), WRONG)


def choice(good, bad):
    return st.sampled_from(good), st.sampled_from(good + bad)


# (section, field) -> (valid values, any values).
FIELDS_DRAWN = {
    ("simulation", "duration_s"): number(1.2, 2.0, -0.5, 3.0),
    ("simulation", "transient_s"): number(0.1, 0.8, -0.5, 2.5),
    ("simulation", "seed"): (st.integers(0, 2**64 - 1), st.one_of(st.integers(-3, 2**64 + 3), WRONG)),
    ("wind", "mean_speed_m_s"): number(4.0, 24.0, -2.0, 130.0),
    ("wind", "dt_s"): number(0.05, 0.2, -0.05, 1.0),
    ("wind", "shear_exponent"): number(0.0, 0.4, -1.0, 2.0),
    ("wind", "spectrum"): choice(["paper", "iec"], ["kaimal", 3, "IEC", "Paper"]),
    ("wind", "coherence"): choice(["paper-product", "iec", "none", "paper-davenport"], ["x", None, "PAPER_DAVENPORT"]),
    ("wind", "turbulence_class"): choice(["A", "b", "C"], ["D", 1]),
    ("wind", "tower_shadow"): (st.booleans(), st.one_of(st.booleans(), WRONG)),
    ("turbine", "pitch_deg"): number(-2.0, 15.0, -40.0, 100.0),
    ("turbine", "rho_kg_m3"): number(1.0, 1.3, -0.5, 3.0),
    ("turbine", "rotor_speed_rpm"): (
        st.one_of(st.none(), st.floats(8.0, 16.0)),
        st.one_of(st.none(), st.floats(-1.0, 150.0), NONFINITE, WRONG),
    ),
    ("turbine", "tip_loss"): (st.booleans(), st.one_of(st.booleans(), WRONG)),
    ("gearbox", "planet_count"): integer(3, 5, -1, 7),
    ("gearbox", "input_power_w"): number(5e5, 3e6, -1e6, 5e6),
    ("gearbox", "mesh_damping_ratio"): number(0.02, 0.15, -0.1, 1.2),
    ("gearbox", "sun_planet_mesh_n_per_m"): number(5e9, 3e10, -1e9, 6e10),
    ("gearbox", "planet_support_n_per_m"): number(5e7, 1e9, -1e7, 1e10),
    ("gearbox", "helix_angle_deg"): number(8.0, 25.0, -10.0, 60.0),
}


@st.composite
def overrides(draw, valid):
    keys = list(FIELDS_DRAWN)
    chosen = draw(st.lists(st.sampled_from(keys), min_size=1, max_size=5, unique=True))
    d = {
        # The short case every valid draw runs; the drawn fields below may replace these.
        "simulation": {"duration_s": 1.5, "transient_s": 0.5},
        "wind": {"grid_ny": 8, "grid_nz": 8},
    }
    for section, name in chosen:
        d.setdefault(section, {})[name] = draw(FIELDS_DRAWN[(section, name)][0 if valid else 1])
    return d


def _assert_names_fields(e):
    assert e.field, f"no field named: {e}"
    for part in str(e.field).split(","):
        leaf = part.strip().split(".")[-1].split("[")[0]
        assert leaf in FIELDS, f"field {e.field!r} is not a scenario field: {e}"


SETTINGS = dict(deadline=None, database=None, derandomize=True)


def _refused_with_a_field(d):
    """Validate `d`; True (and the error checked) when it is refused."""
    try:
        windtrain.Scenario.from_dict(d)
    except windtrain.ConfigError as e:
        _assert_names_fields(e)
        return True
    return False


@settings(max_examples=15, suppress_health_check=[HealthCheck.too_slow], **SETTINGS)
@given(overrides(valid=True))
def test_a_config_that_validates_runs_a_short_case_with_finite_outputs(d):
    if _refused_with_a_field(d):
        event("refused (a cross-field check)")
        return
    try:
        r = windtrain.run_scenario(d, n_threads=1)
    except windtrain.ConfigError as e:
        # A check only a run can make (the rotor against the grid, a gear step count), named.
        event("refused by the run")
        _assert_names_fields(e)
        return
    except windtrain.SimulationError as e:
        event("failed")
        assert str(e) and "internal error" not in str(e)
        return
    event("ran")
    for mesh, stats in r.load_sharing.items():
        assert math.isfinite(stats["global_sl"]), (mesh, stats)
    for name in ("hub_torque_n_m", "thrust_n"):
        assert all(math.isfinite(x) for x in getattr(r.aero, name)), name


@settings(max_examples=300, **SETTINGS)
@given(overrides(valid=False))
def test_a_config_that_does_not_validate_names_a_field(d):
    event("refused" if _refused_with_a_field(d) else "valid")
    # The section classes validate exactly as the scenario does: a section refused by its class
    # is refused inside the scenario too, with a field named.
    classes = {
        "wind": windtrain.WindConfig,
        "turbine": windtrain.TurbineConfig,
        "gearbox": windtrain.GearboxConfig,
    }
    for section, cls in classes.items():
        if section not in d:
            continue
        try:
            cls.from_dict(d[section])
        except windtrain.ConfigError as e:
            _assert_names_fields(e)
            with pytest.raises(windtrain.ConfigError):
                windtrain.Scenario.from_dict({section: d[section]})
