//! The shipped calibrated scenario (data/scenarios/paper-calibrated.toml) against the targets it
//! was fitted to: the paper's Table 3 first row.

use windtrain_core::Progress;
use windtrain_study::Scenario;

/// The calibration quantities `names` of one ordinary forward run of `s`.
fn forward(s: &Scenario, names: &[&str]) -> Result<Vec<f64>, String> {
    let r = windtrain_study::run_scenario(s, &Progress::new()).map_err(|e| e.to_string())?;
    names
        .iter()
        .map(|n| {
            windtrain_study::calibrate::Quantity::from_name(n)
                .map(|q| q.of(&r.load_sharing, &r.planet_sharing))
                .ok_or_else(|| format!("no quantity {n}"))
        })
        .collect()
}

#[test]
fn the_shipped_calibration_reproduces_table3_first_row() {
    // data/scenarios/paper-calibrated.toml under the Table 3 first-row conditions gives the
    // targets it was fitted to (to the calibration's 1e-4 tolerance), and differs from the
    // default only in the gearbox fields its header lists.
    use windtrain_paper::{gearbox_differences, paper_calibrated_scenario};
    use windtrain_study::calibrate::{paper_table3_conditions, with_conditions};
    let d = Scenario::default();
    let c = paper_calibrated_scenario(&d).unwrap();
    let fields: Vec<String> = gearbox_differences(&d, &c)
        .into_iter()
        .map(|(f, ..)| f)
        .collect();
    assert_eq!(
        fields,
        [
            "gearbox.planet_coupling_n_per_m",
            "gearbox.planet_support_n_per_m",
            "gearbox.ring_support_n_per_m",
            "gearbox.sun_support_n_per_m",
            "gearbox.te_ring_planet_m",
        ]
    );
    let case = with_conditions(&c, &paper_table3_conditions(&c)).unwrap();
    let v = forward(&case, &["rp_left", "sp_left"]).unwrap();
    assert!((v[0] - 1.2127).abs() < 1e-4, "SL_rp^L {}", v[0]);
    assert!((v[1] - 1.0360).abs() < 1e-4, "SL_sp^L {}", v[1]);
}
