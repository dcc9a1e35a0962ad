//! Against CCBlade (WISDEM 4.2.9, Ning's residual-in-phi solver) on the NREL 5 MW rotor with
//! linear polar interpolation: V = 8 m/s, rho 1.225, pitch 0, tip loss on, hub loss off, drag in
//! the induction, no precone, tilt or shear. Reference numbers and the script that made them:
//! scripts/peers/aero/ccblade_reference.{py,json} (CCBlade run on the same deck files windtrain
//! ships; identical to /work/shared/reference/bem.md section 4 at 4 decimals).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::{OperatingPoint, Turbine, steady_point};

const REF_JSON: &str = include_str!("../../../../scripts/peers/aero/ccblade_reference.json");

fn ccblade_setup() -> Turbine {
    let mut t = Turbine::nrel5mw().unwrap();
    t.cone_rad = 0.0;
    t.tilt_rad = 0.0;
    t.rho_kg_m3 = 1.225;
    t.switches.tip_loss = true;
    t.switches.hub_loss = false;
    t.switches.high_induction = true;
    t.switches.wake_rotation = true;
    t.switches.drag_in_induction = true;
    t
}

#[test]
fn cp_ct_cq_match_ccblade() {
    let r: serde_json::Value = serde_json::from_str(REF_JSON).unwrap();
    let col = |k: &str| -> Vec<f64> {
        r[k].as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let (tsr, cp, ct, cq) = (col("tsr"), col("cp"), col("ct"), col("cq"));
    assert_eq!(tsr.len(), 10);
    let t = ccblade_setup();
    for i in 0..tsr.len() {
        let op = OperatingPoint::from_tsr(&t, 8.0, tsr[i], 0.0);
        let s = steady_point(&t, &op).unwrap();
        println!(
            "TSR {:4.1}: cp {:.6} (ref {:.6})  ct {:.6} (ref {:.6})",
            tsr[i], s.cp, cp[i], s.ct, ct[i]
        );
        // Issue 4 accepts |dCp|, |dCt| <= 0.002. Same equations and the same linear polars: the
        // only differences are the root-finder tolerances (1e-10 rad here, brentq's default in
        // CCBlade) and the 6-decimal rounding of the stored reference (5e-7), so 2e-6 is held.
        assert!(
            (s.cp - cp[i]).abs() <= 2e-6,
            "TSR {}: cp {} vs {}",
            tsr[i],
            s.cp,
            cp[i]
        );
        assert!(
            (s.ct - ct[i]).abs() <= 2e-6,
            "TSR {}: ct {} vs {}",
            tsr[i],
            s.ct,
            ct[i]
        );
        assert!(
            (s.cq - cq[i]).abs() <= 2e-6,
            "TSR {}: cq {} vs {}",
            tsr[i],
            s.cq,
            cq[i]
        );
        assert_eq!(s.status.no_valid_phi, 0);
        assert_eq!(s.status.fallback, 0);
    }
}

const PAPER_JSON: &str = include_str!("../../../../scripts/peers/aero/ccblade_paper.json");

#[test]
fn paper_rotor_matches_ccblade() {
    // CCBlade run on the exported paper blade with the same predicted polars (linear),
    // tip and hub loss on: scripts/peers/aero/ccblade_paper.{py,json}.
    let r: serde_json::Value = serde_json::from_str(PAPER_JSON).unwrap();
    let col = |k: &str| -> Vec<f64> {
        r[k].as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let t = Turbine::paper().unwrap();
    let (v, p, q, th) = (
        col("wind_speed_m_s"),
        col("power_w"),
        col("torque_n_m"),
        col("thrust_n"),
    );
    for i in 0..v.len() {
        let op = OperatingPoint {
            wind_speed_m_s: v[i],
            rotor_speed_rpm: 11.0,
            pitch_rad: 0.0,
        };
        let s = steady_point(&t, &op).unwrap();
        // same equations, same data: only the root tolerance differs (1e-5 relative is loose)
        assert!(
            (s.power_w - p[i]).abs() < 1e-5 * p[i],
            "V {}: {} vs {}",
            v[i],
            s.power_w,
            p[i]
        );
        assert!((s.torque_n_m - q[i]).abs() < 1e-5 * q[i]);
        assert!((s.thrust_n - th[i]).abs() < 1e-5 * th[i]);
    }
}
