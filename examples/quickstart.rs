//! Quickstart: run the paper's default scenario for a few seconds, wind -> rotor -> gearbox, and
//! print the hub torque and the global load-sharing coefficients.
//!
//! `cargo run --release --example quickstart`

use windtrain::core::Progress;
use windtrain::study::{Scenario, run_scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut scenario = Scenario::default();
    scenario.simulation.duration_s = 4.0;
    scenario.simulation.transient_s = 1.0;
    let result = run_scenario(&scenario, &Progress::new())?;
    let torque = &result.aero.hub_torque_n_m;
    let mean = torque.iter().sum::<f64>() / torque.len() as f64;
    println!(
        "hub wind {:.2} m/s, mean hub torque {:.3} MN m",
        result.aero.hub_mean_speed_m_s,
        mean / 1e6
    );
    let ls = &result.load_sharing;
    println!(
        "SL_rp^L {:.4}  SL_rp^R {:.4}  SL_sp^L {:.4}  SL_sp^R {:.4}",
        ls.rp_left.global_sl, ls.rp_right.global_sl, ls.sp_left.global_sl, ls.sp_right.global_sl
    );
    let t = result.timing_s;
    println!(
        "wall time: wind {:.2} s, aero {:.2} s, gear {:.2} s (RK4 step {:.2e} s)",
        t.wind_s, t.aero_s, t.gear_s, result.gear.step_s
    );
    Ok(())
}
