//! Quick timing of the aero kernels (the criterion bench is benches/aero.rs; this example only
//! builds this crate): `cargo run --release -p windtrain-aero --example timing`. Reports wall
//! time and process CPU time (from /proc/self/stat, 10 ms ticks; the loops run long enough), since
//! on the shared machine the wall time includes waiting for a core.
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

/// User + system CPU time of this process, s (Linux /proc; NaN elsewhere).
fn cpu_s() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    let Some(rest) = s.rsplit(')').next() else {
        return f64::NAN;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| {
        f.get(i)
            .and_then(|x| x.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (tick(11) + tick(12)) / 100.0
}

fn time<F: FnMut() -> f64>(label: &str, n: usize, unit: f64, unit_name: &str, mut f: F) -> f64 {
    let (w0, c0) = (Instant::now(), cpu_s());
    let mut acc = 0.0;
    for _ in 0..n {
        acc += f();
    }
    let (w, c) = (w0.elapsed().as_secs_f64(), cpu_s() - c0);
    println!(
        "{label}: wall {:.2} {unit_name}, cpu {:.2} {unit_name}",
        w / n as f64 * unit,
        c / n as f64 * unit
    );
    acc
}

fn main() -> Result<(), windtrain_aero::AeroError> {
    let mut t = Turbine::nrel5mw()?;
    t.cone_rad = 0.0;
    t.tilt_rad = 0.0;
    t.switches.hub_loss = false;
    let op = OperatingPoint::from_tsr(&t, 8.0, 7.5, 0.0);
    let mut acc = time("steady point nrel5mw", 50_000, 1e6, "us", || {
        steady_point(&t, &op).map(|s| s.cp).unwrap_or(f64::NAN)
    });
    let tsr = linspace(2.0, 12.0, 100);
    acc += time("100-point table", 500, 1e3, "ms", || {
        performance_table(&t, 8.0, &tsr, &[0.0])
            .map(|s| s.cp[50][0])
            .unwrap_or(f64::NAN)
    });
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
        let label = format!("10 s at dt 0.01 s, paper 3x19, shear 0.2, oye {dyn_inflow}");
        acc += time(&label, 60, 1e3, "ms", || {
            simulate(&paper, &inflow, &run, &Progress::new())
                .map(|s| s.hub_torque_n_m[500])
                .unwrap_or(f64::NAN)
        });
    }
    println!("checksum {acc:.3}");
    Ok(())
}
