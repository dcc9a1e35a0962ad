//! Blade root bending moments of the time march (issue 11), checked against integrals of the
//! recorded element loads computed here independently (trapezoid rule over the nodes hub, r_1 ..
//! r_n, tip with zero load at hub and tip, as the rotor integration defines the span), and
//! against the hub torque through the moment balance about the shaft.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::{AeroRunConfig, AeroTimeSeries, Turbine, TurbineConfig, simulate};
use windtrain_core::{Progress, UniformInflow};

/// Trapezoid integral of `f` (one value per element) over [hub, r_1, ..., r_n, tip] with zero
/// at the hub and the tip.
fn trapezoid(t: &Turbine, f: &[f64]) -> f64 {
    let r = &t.blade.r_m;
    let mut x = vec![t.hub_radius_m];
    x.extend(r);
    x.push(t.tip_radius_m);
    let mut y = vec![0.0];
    y.extend(f);
    y.push(0.0);
    (0..x.len() - 1)
        .map(|j| 0.5 * (x[j + 1] - x[j]) * (y[j] + y[j + 1]))
        .sum()
}

fn march(t: &Turbine, yaw_rad: f64) -> AeroTimeSeries {
    let run = AeroRunConfig {
        dt_s: 0.05,
        duration_s: 3.0,
        record_elements: true,
        yaw_misalignment_rad: yaw_rad,
        ..Default::default()
    };
    simulate(
        t,
        &UniformInflow { speed_m_s: 11.0 },
        &run,
        &Progress::new(),
    )
    .unwrap()
}

/// Check flap, edge and the torque balance at every step; `cone` is the turbine's.
fn check(t: &Turbine, ts: &AeroTimeSeries) {
    let e = ts.elements.as_ref().unwrap();
    let (nb, ne) = (e.n_blades, e.n_elements);
    let r_root = t.hub_radius_m;
    let cc = t.cone_rad.cos();
    for k in 0..ts.len() {
        let mut edge_sum = 0.0;
        let mut ft_sum = 0.0;
        for b in 0..nb {
            let base = (k * nb + b) * ne;
            let fnv = &e.fn_n_per_m[base..base + ne];
            let ftv = &e.ft_n_per_m[base..base + ne];
            let arm = |f: &[f64]| -> Vec<f64> {
                f.iter()
                    .zip(&t.blade.r_m)
                    .map(|(f, r)| f * (r - r_root))
                    .collect()
            };
            let flap = trapezoid(t, &arm(fnv));
            let edge = trapezoid(t, &arm(ftv));
            let got_flap = ts.blade_root_flap_moment_n_m[b][k];
            let got_edge = ts.blade_root_edge_moment_n_m[b][k];
            // same sums in another order: rounding only
            assert!(
                (got_flap - flap).abs() < 1e-12 * flap.abs(),
                "{got_flap} {flap}"
            );
            assert!(
                (got_edge - edge).abs() < 1e-12 * edge.abs(),
                "{got_edge} {edge}"
            );
            // positive bending downwind in the operating rotor
            assert!(got_flap > 0.0 && got_edge > 0.0);
            edge_sum += got_edge;
            ft_sum += trapezoid(t, ftv);
        }
        // Moment balance about the shaft: the normal load Fn acts along m = cos(cone) n +
        // sin(cone) e_r, which has no moment about n through the blade axis, so only Ft drives:
        //   T_hub = cos(cone) sum_b int Ft r dr
        //         = cos(cone) (sum_b M_edge,b + r_root sum_b F_t,b),
        // i.e. sum_b M_edge,b + r_root sum_b F_t,b = T_hub exactly for an unconed rotor.
        let torque = ts.hub_torque_n_m[k];
        let balance = cc * (edge_sum + r_root * ft_sum);
        assert!(
            (balance - torque).abs() < 1e-10 * torque.abs(),
            "step {k}: {balance} vs {torque}"
        );
    }
}

#[test]
fn root_moments_are_the_integrals_of_the_element_loads_and_balance_the_hub_torque() {
    // paper rotor (unconed): sum_b M_edge + r_root sum_b F_t = T_hub
    let t = Turbine::paper().unwrap();
    assert_eq!(t.cone_rad, 0.0);
    check(&t, &march(&t, 0.0));
    // yawed: the same identities hold step by step (the loads vary with azimuth)
    check(&t, &march(&t, 0.3));
    // NREL 5 MW deck as users get it: cone 2.5 deg, tilt 5 deg, with the cos(cone) factor
    let deck = TurbineConfig {
        kind: "nrel5mw".into(),
        ..Default::default()
    }
    .to_turbine()
    .unwrap();
    assert!(deck.cone_rad > 0.0);
    check(&deck, &march(&deck, 0.0));
}

#[test]
fn uniform_aligned_wind_gives_equal_constant_root_moments() {
    // Uniform wind, no tilt or yaw: every blade at every azimuth sees the same inflow, so the
    // root moments are the same for all blades and steps (to the element solution's tolerance,
    // Brent 1e-10 rad in phi from different warm starts).
    let t = Turbine::paper().unwrap();
    let ts = march(&t, 0.0);
    let f0 = ts.blade_root_flap_moment_n_m[0][0];
    let e0 = ts.blade_root_edge_moment_n_m[0][0];
    for b in 0..t.n_blades {
        for k in 0..ts.len() {
            assert!((ts.blade_root_flap_moment_n_m[b][k] - f0).abs() < 1e-8 * f0);
            assert!((ts.blade_root_edge_moment_n_m[b][k] - e0).abs() < 1e-8 * e0);
        }
    }
    println!("paper rotor, 11 m/s: flap {f0:.4e} N m, edge {e0:.4e} N m per blade");
}
