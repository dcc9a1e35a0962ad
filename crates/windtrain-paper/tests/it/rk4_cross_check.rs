//! The default gear integrator (`auto`: the exact discretisation on the paper's linear
//! constant-stiffness gearbox) against RK4, the paper's method and the reference, per analysis of
//! `windtrain paper` that runs the gear stage: the stiffness grids, the effect runs, a table, the
//! seed spread and the wind-speed bins, on the default and on the shipped calibrated scenario.
//!
//! Tolerance: 1e-5 on every SL and K_gamma (absolute; SL is about 1.0-1.3), the level,
//! except the calibrated scenario's stiffness grid (3e-5, below). Measured (2026-12-21): at most
//! 4.2e-6 in every analysis of the default scenario and in the calibrated Table 3 rows, and
//! 2.2e-5 in one case of the calibrated grid (SL_rp^L at K_s = 1e9, K_p = 1e8 N/m, where the
//! coarse exact steps miss part of a sharp peak). The two integrators
//! differ by RK4's truncation error (step 0.9 x its stability limit, forces within ~1e-9 of each
//! other, crates/windtrain-gear/tests/it/exact_discretisation.rs) and by where the maximum of
//! eq. 40 is taken: RK4 at its fine steps, the exact integrator at steps of up to 1/40 of the
//! fastest excitation period, refined by a parabola between them. The parabola's error is of
//! order (SL - 1) (pi / 40)^4 / 12 ~ 1e-6 x (SL - 1) for a sinusoid, and a sharper, turbulent
//! maximum leaves a few 1e-6 to a few 1e-5; 3e-5 is still below what a reader can see in a
//! four-decimal table.

use windtrain_core::Progress;
use windtrain_gear::GearIntegrator;
use windtrain_paper::analyses::{
    K_SUN, effect_runs, one_factor_table, seed_spread, stiffness_grid, wind_speed_bins,
};
use windtrain_paper::paper_calibrated_scenario;
use windtrain_study::Scenario;
use windtrain_study::paper_tables::TABLE3;

/// Largest accepted |SL_auto - SL_rk4| (module docs).
const TOL: f64 = 1e-5;

/// The calibrated grid's bound (module docs: one sharp peak measured at 2.2e-5).
const TOL_CALIBRATED_GRID: f64 = 3e-5;

/// Short cases (0.8 s, 0.3 s transient) of `s` under auto (the default) and under RK4.
fn pair(mut s: Scenario) -> (Scenario, Scenario) {
    s.simulation.duration_s = 1.0;
    s.simulation.transient_s = 0.3;
    s.study.paper.case_duration_s = 0.8;
    s.study.paper.case_transient_s = 0.3;
    assert_eq!(s.gear_solver.integrator, GearIntegrator::Auto);
    let mut r = s.clone();
    r.gear_solver.integrator = GearIntegrator::Rk4;
    (s, r)
}

/// The default and the shipped calibrated scenario (a helper, so it returns the error and the
/// tests unwrap it).
fn scenarios() -> Result<Vec<(&'static str, Scenario)>, String> {
    let d = Scenario::default();
    let c = paper_calibrated_scenario(&d).map_err(|e| e.to_string())?;
    Ok(vec![("default", d), ("calibrated", c)])
}

/// Assert |a - b| <= TOL for every pair, naming the value; returns the largest difference.
fn close(what: &str, a: &[f64], b: &[f64]) -> f64 {
    close_to(what, a, b, TOL)
}

/// [`close`] with the bound `tol`.
fn close_to(what: &str, a: &[f64], b: &[f64], tol: f64) -> f64 {
    assert_eq!(a.len(), b.len(), "{what}");
    let (mut worst, mut at) = (0.0_f64, 0);
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(x.is_finite() && y.is_finite(), "{what}[{i}]: {x} vs {y}");
        if (x - y).abs() > worst {
            (worst, at) = ((x - y).abs(), i);
        }
    }
    eprintln!(
        "{what}: worst |auto - rk4| {worst:.2e} over {} values",
        a.len()
    );
    assert!(
        worst <= tol,
        "{what}[{at}]: auto {} vs rk4 {} (diff {worst:.2e})",
        a[at],
        b[at]
    );
    worst
}

fn flat(g: &[Vec<f64>]) -> Vec<f64> {
    g.iter().flatten().copied().collect()
}

#[test]
fn stiffness_grids_agree_with_rk4() {
    for (name, s) in scenarios().unwrap() {
        let (a, r) = pair(s);
        let k = [1e7, 1e9];
        let kp = [1e8];
        let p = Progress::new();
        let ga = stiffness_grid(&a, K_SUN, &k, &kp, None, false, &p).unwrap();
        let gr = stiffness_grid(&r, K_SUN, &k, &kp, None, false, &p).unwrap();
        for (what, x, y) in [
            ("sl_rp_left", &ga.sl_rp_left, &gr.sl_rp_left),
            ("sl_rp_right", &ga.sl_rp_right, &gr.sl_rp_right),
            ("sl_sp_left", &ga.sl_sp_left, &gr.sl_sp_left),
            ("sl_sp_right", &ga.sl_sp_right, &gr.sl_sp_right),
            ("k_gamma", &ga.k_gamma, &gr.k_gamma),
        ] {
            let tol = if name == "calibrated" {
                TOL_CALIBRATED_GRID
            } else {
                TOL
            };
            close_to(&format!("{name} grid {what}"), &flat(x), &flat(y), tol);
        }
    }
}

#[test]
fn effect_runs_agree_with_rk4() {
    let (a, r) = pair(Scenario::default());
    let p = Progress::new();
    let ea = effect_runs(&a, &p).unwrap();
    let er = effect_runs(&r, &p).unwrap();
    for (what, x, y) in [
        ("all", &ea.all, &er.all),
        ("no_turbulence", &ea.no_turbulence, &er.no_turbulence),
        ("no_tower_shadow", &ea.no_tower_shadow, &er.no_tower_shadow),
        ("no_wind_shear", &ea.no_wind_shear, &er.no_wind_shear),
        ("steady", &ea.steady, &er.steady),
    ] {
        assert_eq!(x.gear.integrator, "exact", "{what}");
        assert_eq!(y.gear.integrator, "rk4", "{what}");
        let sa: Vec<f64> = x.load_sharing.iter().map(|(_, _, w)| w.global_sl).collect();
        let sr: Vec<f64> = y.load_sharing.iter().map(|(_, _, w)| w.global_sl).collect();
        close(&format!("effect run {what} SL"), &sa, &sr);
        close(
            &format!("effect run {what} K_gamma"),
            &[x.planet_sharing.k_gamma],
            &[y.planet_sharing.k_gamma],
        );
    }
}

#[test]
fn table3_rows_agree_with_rk4() {
    for (name, s) in scenarios().unwrap() {
        let (a, r) = pair(s);
        let p = Progress::new();
        let v = [0.0, 0.32];
        let run = |s: &Scenario| {
            one_factor_table(
                s,
                TABLE3.parameter,
                &v,
                TABLE3.effects,
                "t3",
                None,
                false,
                &p,
            )
            .unwrap()
        };
        let (ta, tr) = (run(&a), run(&r));
        let sl = |t: &windtrain_paper::analyses::OneFactorTable| -> Vec<f64> {
            t.rows
                .iter()
                .flat_map(|row| {
                    let s = row.sl.unwrap();
                    [
                        s.rp_left,
                        s.rp_right,
                        s.sp_left,
                        s.sp_right,
                        row.k_gamma.unwrap(),
                    ]
                })
                .collect()
        };
        close(
            &format!("{name} table 3 SL and K_gamma"),
            &sl(&ta),
            &sl(&tr),
        );
    }
}

#[test]
fn seeds_and_wind_bins_agree_with_rk4() {
    let (a, r) = pair(Scenario::default());
    let p = Progress::new();
    let (sa, sr) = (
        seed_spread(&a, 2, &p).unwrap(),
        seed_spread(&r, 2, &p).unwrap(),
    );
    for (what, x, y) in [
        ("sl_rp_left", &sa.sl_rp_left, &sr.sl_rp_left),
        ("sl_sp_left", &sa.sl_sp_left, &sr.sl_sp_left),
        ("k_gamma", &sa.k_gamma_per_seed, &sr.k_gamma_per_seed),
    ] {
        close(&format!("seeds {what}"), x, y);
    }
    let speeds = [8.0, 15.0];
    let (ba, br) = (
        wind_speed_bins(&a, &speeds, &p).unwrap(),
        wind_speed_bins(&r, &speeds, &p).unwrap(),
    );
    let sl = |b: &windtrain_paper::analyses::WindBins| -> Vec<f64> {
        b.rows
            .iter()
            .flat_map(|row| {
                let s = row.sl.unwrap();
                [
                    s.rp_left,
                    s.rp_right,
                    s.sp_left,
                    s.sp_right,
                    row.k_gamma.unwrap(),
                ]
            })
            .collect()
    };
    close("wind bins SL and K_gamma", &sl(&ba), &sl(&br));
}

#[test]
fn the_report_says_which_gear_integrator_ran_and_why() {
    // The intro of report.html and summary.json's gear_integrator name the integrator and the
    // reason (Figs 9-11 only: the statement depends on the scenario, not on the analyses run).
    let dir =
        std::env::temp_dir().join(format!("windtrain-paper-integrator-{}", std::process::id()));
    for (integrator, ran, why) in [
        (GearIntegrator::Auto, "exact", "auto (the default)"),
        (GearIntegrator::Rk4, "rk4", "the reference"),
    ] {
        let mut s = pair(Scenario::default()).0;
        s.gear_solver.integrator = integrator;
        let only = [windtrain_paper::Analysis::Revolution];
        let r = windtrain_paper::run_paper(&s, &only, None, false, &Progress::new()).unwrap();
        windtrain_paper::write_paper(&r, &dir).unwrap();
        let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
        assert!(html.contains(&format!("Gear integrator: {ran}; ")), "{ran}");
        assert!(html.contains(why), "{why}");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(v["gear_integrator"]["ran"], ran);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
