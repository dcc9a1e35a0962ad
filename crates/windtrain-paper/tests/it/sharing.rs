//! Planet sharing told apart from the helix split (issue 20): the herringbone-tie table on the
//! calibrated scenario, the wind-speed bins under the turbine's controller, and the eq. 41 rates'
//! independence of the gearbox.

use windtrain_core::Progress;
use windtrain_gear::GearIntegrator;
use windtrain_paper::analyses::{contribution_analysis, effect_runs, wind_speed_bins};
use windtrain_paper::paper_calibrated_scenario;
use windtrain_paper::tie::{TIE_STIFFNESSES_N_PER_M, herringbone_tie};
use windtrain_study::Scenario;

#[test]
fn the_tie_moves_the_per_half_sl_and_leaves_planet_sharing_alone() {
    let c = paper_calibrated_scenario(&Scenario::default()).unwrap();
    let t = herringbone_tie(&c, &TIE_STIFFNESSES_N_PER_M, &Progress::new()).unwrap();
    assert_eq!(t.integrator, "exact");
    assert_eq!(t.rows.len(), 4);
    // The stiffest tie (1e11 N/m) drives the per-half split past N = 3 (the review's 3.043): its
    // ring meshes pull, so that window has no SL (NaN since the tensile rule) and is flagged.
    let last = t.rows.last().unwrap();
    assert!(last.sl.unwrap().rp_left.is_nan(), "{last:?}");
    assert!(last.tensile_output_samples.unwrap() > 0, "{last:?}");
    let valid: Vec<_> = t
        .rows
        .iter()
        .filter(|r| r.sl.unwrap().rp_left.is_finite())
        .collect();
    assert_eq!(valid.len(), 3);
    let sl: Vec<_> = valid.iter().map(|r| r.sl.unwrap()).collect();
    let whole: Vec<_> = valid.iter().map(|r| r.whole.unwrap()).collect();
    // Tie off is the scenario as fitted: the paper's Table 3 first row. Tolerance: the
    // calibration's 1e-4 (an RK4 fit, tests/it/calibrated.rs) plus the exact integrator's
    // sampling of the maximum between steps (review L1: up to 1.7e-4 on stiff sets).
    assert!((sl[0].rp_left - 1.2127).abs() < 3e-4, "{}", sl[0].rp_left);
    assert!((sl[0].sp_left - 1.0360).abs() < 3e-4, "{}", sl[0].sp_left);
    // A stiffer tie holds the halves together: the per-half split grows monotonically.
    for k in 1..sl.len() {
        assert!(sl[k].rp_left > sl[k - 1].rp_left, "{sl:?}");
    }
    // Whole-planet sharing (F^L + F^R) does not depend on how the halves are held together: an
    // internal force between the two halves of one member cancels in the member's total. 1e-3:
    // the review measured 1.0019 at every tie.
    for w in &whole {
        assert!((w.k_gamma - whole[0].k_gamma).abs() < 1e-3, "{whole:?}");
        assert!(w.k_gamma >= 1.0 && w.k_gamma < 1.01, "{w:?}");
        // K_gamma is the larger whole-planet SL, by definition (IEC 61400-4).
        assert_eq!(w.k_gamma, w.sl.ring_planet.max(w.sl.sun_planet));
    }
    // With the planets sharing evenly (whole ~ 1) and the helices of the others near an even
    // split, the per-half SL is about twice the largest helix share: 1.2127 = 2 x 0.606.
    let h = whole[0].helix_left_share.ring_planet;
    let big = h.max.max(1.0 - h.min);
    assert!(
        (2.0 * big - sl[0].rp_left).abs() < 0.02,
        "{h:?} {}",
        sl[0].rp_left
    );
    assert_eq!(whole[0].ring_split_text(), "61/39");
}

#[test]
fn the_wind_bins_pitch_above_rated_and_hold_the_torque() {
    let mut s = Scenario::default();
    s.wind.grid_ny = 8;
    s.wind.grid_nz = 8;
    // Long enough for the pitch loop (8 deg/s rate limit, 1 s integral time) to settle.
    s.study.paper.case_duration_s = 8.0;
    s.study.paper.case_transient_s = 4.0;
    let w = wind_speed_bins(&s, &[8.0, 20.0], &Progress::new()).unwrap();
    assert_eq!(w.control_mode, "fixed-speed-pitch");
    let (low, high) = (&w.rows[0], &w.rows[1]);
    assert!(low.error.is_none() && high.error.is_none(), "{w:?}");
    // Below rated the pitch rests at its minimum (0 deg); above rated it feathers.
    assert!(low.mean_pitch_deg.unwrap() < 0.5, "{low:?}");
    assert!(high.mean_pitch_deg.unwrap() > 5.0, "{high:?}");
    // The controller holds the rated power at the fixed 11 rpm: the hub torque near
    // P / Omega = 1.5 MW / 1.152 rad/s = 1.30 MN m (aero torque, before the drivetrain losses;
    // 1.5x leaves room for turbulence and the loop's lag), where the fixed pitch gave 3x.
    let rated = 1.5e6 / (11.0 * std::f64::consts::TAU / 60.0);
    let t = high.mean_hub_torque_n_m.unwrap();
    assert!(t < 1.5 * rated && t > 0.7 * rated, "{t} against {rated}");
}

#[test]
fn the_contribution_rates_do_not_depend_on_the_gearbox() {
    // sl_i - 1 = g_i(t) / T(t) in this linear model: the gearbox's g_i cancels in eq. 41's ratios,
    // so two very different gearboxes (default; calibrated, 14 times the TE on stiffer supports)
    // give the same rates from the same torque histories. Both run on the exact integrator (the
    // calibrated supports need a tiny RK4 step).
    let mut d = Scenario::default();
    d.simulation.duration_s = 1.0;
    d.simulation.transient_s = 0.3;
    d.gear_solver.integrator = GearIntegrator::Exact;
    let mut c = paper_calibrated_scenario(&d).unwrap();
    c.gear_solver.integrator = GearIntegrator::Exact;
    let a = contribution_analysis(&effect_runs(&d, &Progress::new()).unwrap()).unwrap();
    let b = contribution_analysis(&effect_runs(&c, &Progress::new()).unwrap()).unwrap();
    for (x, y) in a.signals.iter().zip(&b.signals) {
        let (p, q) = (x.integrated_pct, y.integrated_pct);
        // 0.5 percentage points: the dynamic filtering of the torque differs with the supports;
        // the review found the printed rates (2 decimals) identical on 20 s runs.
        for (u, v) in [
            (p.turbulence, q.turbulence),
            (p.tower_shadow, q.tower_shadow),
            (p.wind_shear, q.wind_shear),
        ] {
            assert!((u - v).abs() < 0.5, "{}: {p:?} against {q:?}", x.signal);
        }
    }
}
