"""The gear stage through Python: matrices, modes against numpy's eigensolver, statics, RK4."""

import pickle

import numpy as np
import pytest

import windtrain
from windtrain import GearModel


@pytest.fixture(scope="module")
def model():
    return GearModel()


def test_matrices_are_symmetric_and_sized(model):
    n = model.dofs
    assert len(model.dof_names) == n
    for m in (model.mass_matrix(), model.stiffness_matrix(), model.damping_matrix()):
        assert m.shape == (n, n)
        # Lin-Parker assembly k V^T V gives symmetric matrices by construction (NOTES.md);
        # 1e-9 of the largest entry allows for summation order.
        np.testing.assert_allclose(m, m.T, atol=1e-9 * np.abs(m).max())


def test_modes_match_numpys_generalised_eigenproblem(model):
    modes = model.modes()
    f = np.sort(modes["frequency_hz"])
    m, k = model.mass_matrix(), model.stiffness_matrix()
    # Independent solver: eig(M^-1 K), omega^2 = lambda.
    lam = np.linalg.eigvals(np.linalg.solve(m, k)).real
    f_np = np.sort(np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi))
    # Relative 1e-6 on the elastic modes (the rigid-body mode is 0 up to rounding).
    np.testing.assert_allclose(f[1:], f_np[1:], rtol=1e-6)
    assert modes["shape"].shape == (f.size, model.dofs)
    assert set(modes["class"]) <= {"rigid-body", "rotational", "translational", "planet"}


def test_identical_planets_share_load_equally_in_statics(model):
    s = model.static_solution(1.302e6)
    # NOTES.md: identical planets, no errors, symmetric supports -> exactly 1 (1e-9: rounding).
    np.testing.assert_allclose(s["sl"], 1.0, atol=1e-9)
    for v in s["global"].values():
        assert v == pytest.approx(1.0, abs=1e-9)


def test_simulate_constant_and_series_torque(model):
    # RK4 by name: the default (auto) runs this linear gearbox exactly, above the RK4 limit.
    sim = {"duration_s": 0.1, "transient_s": 0.02, "output_rate_hz": 1000.0, "integrator": "rk4"}
    r = model.simulate(1.302e6, sim, n_threads=1)
    nt = r["time_s"].size
    assert r["displacement"].shape == (model.dofs, nt)
    # One layout for mesh quantities: (side, planet, time), as run_scenario's GearSeries.
    assert r.sun_planet_force_n.shape == (2, 3, nt) == r.sl_ring_planet.shape
    assert 4 * r.n_planets == len(model.mesh_names)
    t = np.array([0.0, 1.0])
    r2 = model.simulate((t, np.full(2, 1.302e6)), sim)
    # A constant series is the constant torque: same integration, same bits.
    np.testing.assert_array_equal(r.ring_planet_force_n, r2.ring_planet_force_n)
    assert 0 < r["step_s"] <= model.stability_limit()["limit_s"]
    assert r["integrator"] == "rk4"
    auto = model.simulate(1.302e6, {**sim, "integrator": "auto"}, n_threads=1)
    assert auto["integrator"] == "exact" and "linear" in auto["integrator_reason"]


def test_bad_gear_inputs(model):
    with pytest.raises(windtrain.ConfigError, match="torque"):
        model.simulate("lots")  # type: ignore[arg-type]
    with pytest.raises(windtrain.ConfigError, match="step_s"):
        model.simulate(
            1e6, {"duration_s": 0.01, "transient_s": 0.0, "step_s": 1.0, "integrator": "rk4"}
        )
    with pytest.raises(windtrain.ConfigError) as e:
        GearModel({"planet_count": 0})
    assert "planet_count" in str(e.value)


def test_gear_model_pickles(model):
    back = pickle.loads(pickle.dumps(model))
    np.testing.assert_array_equal(back.stiffness_matrix(), model.stiffness_matrix())
