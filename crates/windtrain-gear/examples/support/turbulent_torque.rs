//! The turbulent-looking carrier torque of the campaign-case measurements, shared by
//! `benches/gear.rs` (criterion) and the `campaign_case` example (CPU time) so both time the
//! same input.

use windtrain_gear::TorqueSeries;

/// A turbulent-looking carrier torque at the aero step (0.01 s): `mean` plus about 12 % from 40
/// sinusoids between 0.02 and 5 Hz with fixed phases.
pub fn turbulent_torque(mean: f64, duration_s: f64) -> TorqueSeries {
    let dt = 0.01;
    let n = (duration_s / dt).round() as usize + 2;
    let time_s: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let lines: Vec<(f64, f64)> = (0..40)
        .map(|k| {
            let f = 0.02 * 250f64.powf(k as f64 / 39.0);
            (
                2.0 * std::f64::consts::PI * f,
                1.0 / (1.0 + 6.0 * f).powf(5.0 / 6.0),
            )
        })
        .collect();
    let torque_n_m = time_s
        .iter()
        .map(|&t| {
            let turb: f64 = lines
                .iter()
                .enumerate()
                .map(|(k, &(w, a))| a * (w * t + 2.4 * k as f64).sin())
                .sum();
            mean * (1.0 + 0.05 * turb)
        })
        .collect();
    TorqueSeries { time_s, torque_n_m }
}
