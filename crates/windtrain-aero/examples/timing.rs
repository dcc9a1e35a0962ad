//! Quick wall-clock timing of the aero kernels (the criterion bench is benches/aero.rs; this
//! example only builds this crate): `cargo run --release -p windtrain-aero --example timing`.
use std::time::Instant;

use windtrain_aero::{
    AeroRunConfig, OperatingPoint, Turbine, linspace, performance_table, simulate, steady_point,
};
use windtrain_core::Progress;
use windtrain_wind::Inflow;

struct Shear {
    v: f64,
    h: f64,
}

impl Inflow for Shear {
    fn velocity(&self, _y: f64, z: f64, _t: f64) -> [f64; 3] {
        [self.v * (z.max(1.0) / self.h).powf(0.2), 0.0, 0.0]
    }
    fn hub_mean_speed_m_s(&self) -> f64 {
        self.v
    }
}

fn main() -> Result<(), windtrain_aero::AeroError> {
    let mut t = Turbine::nrel5mw()?;
    t.cone_rad = 0.0;
    t.tilt_rad = 0.0;
    t.switches.hub_loss = false;
    let op = OperatingPoint::from_tsr(&t, 8.0, 7.5, 0.0);
    let n = 2000;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += steady_point(&t, &op)?.cp;
    }
    println!(
        "steady point: {:.2} us ({acc:.1})",
        t0.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let tsr = linspace(2.0, 12.0, 100);
    let t0 = Instant::now();
    for _ in 0..20 {
        acc += performance_table(&t, 8.0, &tsr, &[0.0])?.cp[50][0];
    }
    println!(
        "100-point table: {:.3} ms",
        t0.elapsed().as_secs_f64() / 20.0 * 1e3
    );
    let paper = Turbine::paper()?;
    let inflow = Shear {
        v: 11.0,
        h: paper.hub_height_m,
    };
    for dyn_inflow in [false, true] {
        let run = AeroRunConfig {
            dt_s: 0.01,
            duration_s: 10.0,
            dynamic_inflow: dyn_inflow,
            ..Default::default()
        };
        let t0 = Instant::now();
        for _ in 0..10 {
            acc += simulate(&paper, &inflow, &run, &Progress::new())?.hub_torque_n_m[500];
        }
        println!(
            "10 s at dt 0.01, paper 3x19, oye {dyn_inflow}: {:.2} ms",
            t0.elapsed().as_secs_f64() / 10.0 * 1e3
        );
    }
    println!("checksum {acc:.3}");
    Ok(())
}

#[allow(dead_code)]
fn count() {}
