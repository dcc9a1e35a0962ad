//! Criterion benches of the aero stage (figures and peer ratios in docs/performance.md).
//!
//! - `steady_point_nrel5mw_tsr7.5`: one operating point, NREL 5 MW, CCBlade's settings (peer:
//!   CCBlade 2.15 ms per point);
//! - `table_100_points_nrel5mw`: TSR 2..12 in 100 points at pitch 0 (peer: CCBlade 0.34 s);
//! - `*_nrel5mw_deck*`: the same on the deck as users get it (cone 2.5 deg, tilt 5 deg, hub loss);
//! - `simulate_10s_dt0.01_*`: 10 s azimuth-resolved at dt 0.01 s through power-law shear 0.2
//!   (peer: welib unsteady BEM 20.5 s, NREL 5 MW 3 x 19 nodes, Oye dynamic wake on);
//! - `control_10s_dt0.01_*`: controller overhead (issue 11, target < 10 %): the NREL 5 MW at
//!   16 m/s with shear, Oye on, prescribed 12.1 rpm and 11.95 deg against the rotor-speed degree
//!   of freedom with the ROSCO DISCON.IN controller from the same point; the paper turbine at
//!   16 m/s prescribed against the fixed-speed pitch regulation (which tunes its gain schedule
//!   with the steady solver once per run); `*_quasi_steady` the same pairs with the default
//!   quasi-steady induction (the default run, where the march is cheapest and the controller's
//!   share largest).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use windtrain_aero::{
    AeroRunConfig, ControlConfig, ControlMode, OperatingPoint, Turbine, TurbineConfig, linspace,
    performance_table, simulate, steady_point,
};
use windtrain_core::Inflow;
use windtrain_core::Progress;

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

fn nrel() -> Turbine {
    let mut t = Turbine::nrel5mw().unwrap();
    t.cone_rad = 0.0;
    t.tilt_rad = 0.0;
    t.rho_kg_m3 = 1.225;
    t.switches.hub_loss = false;
    t
}

// Long on purpose: one bench group per case, listed in the order the report prints them.
#[allow(clippy::too_many_lines)]
fn benches(c: &mut Criterion) {
    let t = nrel();
    let op = OperatingPoint::from_tsr(&t, 8.0, 7.5, 0.0);
    c.bench_function("steady_point_nrel5mw_tsr7.5", |b| {
        b.iter(|| steady_point(std::hint::black_box(&t), &op).unwrap().cp)
    });
    let tsr = linspace(2.0, 12.0, 100);
    c.bench_function("table_100_points_nrel5mw", |b| {
        b.iter(|| performance_table(&t, 8.0, &tsr, &[0.0]).unwrap().cp[50][0])
    });
    // The deck as a user gets it (`TurbineConfig(kind="nrel5mw")`, `--turbine nrel5mw`): precone
    // 2.5 deg and shaft tilt 5 deg (so every point averages the blade over azimuth), the
    // configuration's default switches and density.
    let deck = TurbineConfig {
        kind: "nrel5mw".into(),
        ..Default::default()
    }
    .to_turbine()
    .unwrap();
    let op_deck = OperatingPoint::from_tsr(&deck, 8.0, 7.5, 0.0);
    c.bench_function("steady_point_nrel5mw_deck_tsr7.5", |b| {
        b.iter(|| {
            steady_point(std::hint::black_box(&deck), &op_deck)
                .unwrap()
                .cp
        })
    });
    c.bench_function("table_100_points_nrel5mw_deck", |b| {
        b.iter(|| performance_table(&deck, 8.0, &tsr, &[0.0]).unwrap().cp[50][0])
    });
    let mut g = c.benchmark_group("simulate_10s_dt0.01");
    g.sample_size(20);
    let run = AeroRunConfig {
        dt_s: 0.01,
        duration_s: 10.0,
        ..Default::default()
    };
    let dyn_run = AeroRunConfig {
        dynamic_inflow: true,
        ..run.clone()
    };
    let paper = Turbine::paper().unwrap();
    let shear_paper = Shear {
        v: 11.0,
        h: paper.hub_height_m,
    };
    let mut t11 = nrel();
    t11.rotor_speed_rpm = 11.0;
    let shear_nrel = Shear {
        v: 10.0,
        h: t11.hub_height_m,
    };
    g.bench_function("paper_3x19_quasi_steady", |b| {
        b.iter(|| {
            simulate(&paper, &shear_paper, &run, &Progress::new())
                .unwrap()
                .len()
        })
    });
    g.bench_function("paper_3x19_oye", |b| {
        b.iter(|| {
            simulate(&paper, &shear_paper, &dyn_run, &Progress::new())
                .unwrap()
                .len()
        })
    });
    g.bench_function("nrel5mw_3x17_oye_11rpm_10mps", |b| {
        b.iter(|| {
            simulate(&t11, &shear_nrel, &dyn_run, &Progress::new())
                .unwrap()
                .len()
        })
    });
    g.finish();

    let mut g = c.benchmark_group("control_10s_dt0.01");
    g.sample_size(20);
    let mut t16 = nrel();
    t16.rotor_speed_rpm = 12.1;
    t16.pitch_rad = 11.95f64.to_radians();
    let shear16 = Shear {
        v: 16.0,
        h: t16.hub_height_m,
    };
    let rosco_run = AeroRunConfig {
        control: ControlConfig {
            mode: ControlMode::VariableSpeed,
            ..Default::default()
        },
        ..dyn_run.clone()
    };
    g.bench_function("nrel5mw_prescribed_16mps", |b| {
        b.iter(|| {
            simulate(&t16, &shear16, &dyn_run, &Progress::new())
                .unwrap()
                .len()
        })
    });
    g.bench_function("nrel5mw_rosco_16mps", |b| {
        b.iter(|| {
            simulate(&t16, &shear16, &rosco_run, &Progress::new())
                .unwrap()
                .len()
        })
    });
    let shear_p16 = Shear {
        v: 16.0,
        h: paper.hub_height_m,
    };
    let fixed_run = AeroRunConfig {
        control: ControlConfig {
            mode: ControlMode::FixedSpeedPitch,
            ..Default::default()
        },
        ..dyn_run.clone()
    };
    g.bench_function("paper_prescribed_16mps", |b| {
        b.iter(|| {
            simulate(&paper, &shear_p16, &dyn_run, &Progress::new())
                .unwrap()
                .len()
        })
    });
    g.bench_function("paper_fixed_speed_pitch_16mps", |b| {
        b.iter(|| {
            simulate(&paper, &shear_p16, &fixed_run, &Progress::new())
                .unwrap()
                .len()
        })
    });
    // the same four with quasi-steady induction (the default `dynamic_inflow = false`)
    let qs = |r: &AeroRunConfig| AeroRunConfig {
        dynamic_inflow: false,
        ..r.clone()
    };
    let cases = [
        (
            "nrel5mw_prescribed_16mps_quasi_steady",
            &t16,
            &shear16,
            qs(&dyn_run),
        ),
        (
            "nrel5mw_rosco_16mps_quasi_steady",
            &t16,
            &shear16,
            qs(&rosco_run),
        ),
        (
            "paper_prescribed_16mps_quasi_steady",
            &paper,
            &shear_p16,
            qs(&dyn_run),
        ),
        (
            "paper_fixed_speed_pitch_16mps_quasi_steady",
            &paper,
            &shear_p16,
            qs(&fixed_run),
        ),
    ];
    for (name, turbine, wind, r) in &cases {
        g.bench_function(*name, |b| {
            b.iter(|| simulate(turbine, *wind, r, &Progress::new()).unwrap().len())
        });
    }
    g.finish();
}

criterion_group!(aero, benches);
criterion_main!(aero);
