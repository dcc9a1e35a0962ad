"""The paper's analyses (short settings) and the plot helpers on their results."""

import numpy as np
import pytest

import windtrain
from windtrain import paper


@pytest.fixture(scope="module")
def effects(tiny):
    return paper.effect_runs(tiny, n_threads=2)


def test_torque_over_revolution(tiny):
    r = paper.torque_over_revolution(tiny)
    assert [c["label"] for c in r["cases"]][0] == "shear"
    c = r["cases"][0]
    # Three blades' torques sum to the hub torque (shear only, same instants): 1e-9 relative.
    np.testing.assert_allclose(c["blade_torque_n_m"].sum(axis=0), c["hub_torque_n_m"], rtol=1e-9)


def test_stiffness_grid_defaults_and_axes(tiny):
    g = paper.stiffness_grid(tiny, x="ring")
    n = tiny["study.paper.grid_points"]
    assert np.asarray(g["sl_rp_left"]).shape == (n, n)
    assert g["x_parameter"] == paper.K_RING and g["y_parameter"] == paper.K_PLANET
    np.testing.assert_allclose(g["x_n_per_m"], windtrain._windtrain.log_space(1e6, 1e9, n))
    with pytest.raises(windtrain.ConfigError) as e:
        paper.stiffness_grid(tiny, x="carrier")
    assert e.value.field == "x"
    with pytest.raises(windtrain.ConfigError, match="x_n_per_m"):
        paper.stiffness_grid(tiny, x_n_per_m=[])


def test_effect_runs_contribution_and_dynamics(effects):
    c = effects.contribution()
    for s in c["signals"]:
        m = s["robust"]["mean_pct"]
        # The robust definition shares 100 % between the three effects at every sample.
        assert sum(m.values()) == pytest.approx(100.0, rel=1e-9)
    d = effects.dynamics()
    assert {ch["name"] for ch in d["channels"]} >= {"Frp1_L", "Fsp1_R"}
    assert effects["steady"].scenario["wind.turbulence"] is False
    with pytest.raises(windtrain.ConfigError, match="name"):
        effects["nonsense"]


def test_tables_seeds_and_bins(tiny):
    t3 = paper.one_factor_table(tiny, "wind.shear_exponent", [0.0, 0.2])
    assert [r["value"] for r in t3["rows"]] == [0.0, 0.2]
    t4 = paper.one_factor_table(tiny, "wind.tower_top_radius_m", [0.6, 1.0])
    assert "shadow" in t4["effects"]
    s = paper.seed_spread(tiny)
    assert len(s["seeds"]) == tiny["study.paper.seeds"]
    b = paper.wind_speed_bins(tiny, [8.0, 15.0])
    assert len(b["rows"]) == 2
    with pytest.raises(windtrain.ConfigError, match="n_seeds"):
        paper.seed_spread(tiny, 0)


def test_plot_helpers_draw_every_figure(tiny, effects):
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    from windtrain import plot

    field = windtrain.generate_wind({"duration_s": 10.0, "grid_ny": 8, "grid_nz": 8})
    figs = [
        plot.wind_plane(field),
        plot.torque_over_revolution(paper.torque_over_revolution(tiny)),
        plot.stiffness_grid(paper.stiffness_grid(tiny)),
        plot.contribution_rates(effects.contribution(), "sl_sp1_R", "paper"),
        plot.dynamics_comparison(effects.dynamics()),
        plot.one_factor_table(paper.one_factor_table(tiny, values=[0.0, 0.2])),
        plot.run_result(effects["all"]),
    ]
    assert all(isinstance(f, Figure) and f.axes for f in figs)
    with pytest.raises(ValueError, match="signal"):
        plot.contribution_rates(effects.contribution(), "nope")
