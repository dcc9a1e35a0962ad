//! Against CCBlade (WISDEM 4.2.9, Ning's residual-in-phi solver) on the NREL 5 MW rotor with
//! linear polar interpolation: V = 8 m/s, rho 1.225, pitch 0, tip loss on, hub loss off, drag in
//! the induction, no precone, tilt or shear. Reference numbers and the script that made them:
//! scripts/peers/aero/ccblade_reference.{py,json} (also /work/shared/reference/bem.md section 4).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::{OperatingPoint, Turbine, steady_point};

/// CCBlade (linear polars) Cp and Ct at TSR 3..11 (bem.md section 4 table).
const REF: [(f64, f64, f64); 10] = [
    (3.0, 0.1015, 0.2308),
    (4.0, 0.2153, 0.3602),
    (5.0, 0.3540, 0.5066),
    (6.0, 0.4441, 0.6528),
    (7.0, 0.4804, 0.7432),
    (7.5, 0.4854, 0.7775),
    (8.0, 0.4847, 0.8070),
    (9.0, 0.4698, 0.8571),
    (10.0, 0.4447, 0.9009),
    (11.0, 0.4136, 0.9421),
];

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
fn cp_ct_match_ccblade_within_0_002() {
    let t = ccblade_setup();
    for (tsr, cp_ref, ct_ref) in REF {
        let op = OperatingPoint::from_tsr(&t, 8.0, tsr, 0.0);
        let s = steady_point(&t, &op).unwrap();
        println!(
            "TSR {tsr:4.1}: cp {:.4} (ref {cp_ref:.4})  ct {:.4} (ref {ct_ref:.4})",
            s.cp, s.ct
        );
        // Issue 4 accepts |dCp|, |dCt| <= 0.002. Same equations, same linear polars: the only
        // differences are the root-finder tolerance (1e-10 rad here) and summation order, so we
        // hold the tighter 1e-4: the reference is rounded to 4 decimals (+-0.5e-4) plus margin.
        assert!(
            (s.cp - cp_ref).abs() <= 1e-4,
            "TSR {tsr}: cp {} vs {cp_ref}",
            s.cp
        );
        assert!(
            (s.ct - ct_ref).abs() <= 1e-4,
            "TSR {tsr}: ct {} vs {ct_ref}",
            s.ct
        );
        assert_eq!(s.status.no_valid_phi, 0);
    }
}
