//! One gear stage of a campaign case outside criterion, for CPU time: the paper's gearbox under
//! a turbulent-looking torque at the 0.01 s aero step, 200 Hz output (the scenario's), load
//! sharing at every step, no recorder (docs/performance.md "Campaign cost").
//! `cargo build --release -p windtrain-gear --example campaign_case` then
//! `/usr/bin/time target/release/examples/campaign_case exact 600` (or `rk4`).

#[path = "support/turbulent_torque.rs"]
mod turbulent_torque;

use turbulent_torque::turbulent_torque;
use windtrain_core::Progress;
use windtrain_gear::{
    GearIntegrator, GearModel, GearSimConfig, GearboxConfig, NoRecorder, integrate,
};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let integrator = match args.get(1).map(String::as_str) {
        Some("rk4") => GearIntegrator::Rk4,
        Some("exact") | None => GearIntegrator::Exact,
        Some(other) => {
            eprintln!("integrator must be rk4 or exact, not {other}");
            std::process::exit(2);
        }
    };
    let duration_s: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(600.0);
    let cfg = GearboxConfig::default();
    let model = match GearModel::new(&cfg) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("model: {e}");
            std::process::exit(1);
        }
    };
    let torque = turbulent_torque(0.8 * cfg.nominal_carrier_torque_n_m(), duration_s);
    let sim = GearSimConfig {
        duration_s,
        transient_s: 5.0,
        output_rate_hz: 200.0,
        integrator,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    match integrate(
        &model,
        &torque,
        &sim,
        &Progress::new(),
        None,
        &mut NoRecorder,
    ) {
        Ok(r) => {
            let sl = r.load_sharing.map(|(g, _)| g.rp_left.global_sl);
            println!(
                "{integrator:?}: {} steps of {:.4e} s, SL rp_L {:.6}, {:.3} s wall",
                r.step_count,
                r.step_s,
                sl.unwrap_or(f64::NAN),
                t0.elapsed().as_secs_f64()
            )
        }
        Err(e) => {
            eprintln!("integrate: {e}");
            std::process::exit(1);
        }
    }
}
