//! A wind field that does not fit the run is refused before the march: a rotor reaching outside
//! the grid, or a run reading past the end of the series (TurbSim file ID 7 covers (nt - 1) dt,
//! ID 8 and windtrain's synthesis nt dt). `wind_wrap` turns the second into a warning.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::inflow_check::rotor_query_box_m;
use windtrain_aero::{AeroError, AeroRunConfig, Turbine, simulate};
use windtrain_core::{HasKind, Progress};
use windtrain_wind::io::bts::{encode_bts, read_bts_bytes};
use windtrain_wind::{BtsField, Grid};

/// A steady uniform 11 m/s `.bts` on an n x n grid from (y0, z0) with spacing d, nt steps of dt.
fn uniform_bts(name: &str, nt: usize, dt: f64, periodic: bool, width: f64, z0: f64) -> BtsField {
    let n = 6;
    let d = width / (n - 1) as f64;
    let grid = Grid {
        y_m: (0..n).map(|i| -0.5 * width + i as f64 * d).collect(),
        z_m: (0..n).map(|i| z0 + i as f64 * d).collect(),
        dt_s: dt,
        nt,
    };
    let mut data = vec![0.0_f32; 3 * nt * n * n];
    data[..nt * n * n].iter_mut().for_each(|v| *v = 11.0);
    read_bts_bytes(
        &encode_bts(&grid, &data, 11.0, 83.0, periodic, "test"),
        name,
    )
    .unwrap()
}

fn run(duration_s: f64, wind_wrap: bool) -> AeroRunConfig {
    AeroRunConfig {
        dt_s: 0.05,
        duration_s,
        wind_wrap,
        ..AeroRunConfig::default()
    }
}

/// The paper rotor (hub 83 m) through a 100 m grid centred on the hub.
fn covering(name: &str, nt: usize, dt: f64, periodic: bool) -> BtsField {
    uniform_bts(name, nt, dt, periodic, 100.0, 33.0)
}

#[test]
fn a_run_past_the_end_of_the_field_is_an_error_naming_file_and_lengths() {
    let t = Turbine::paper().unwrap();
    // ID 7, 21 steps of 0.5 s: 10 s without repeating; ID 8, 20 steps: also 10 s.
    for (periodic, nt, kind) in [(false, 21, "non-periodic"), (true, 20, "periodic")] {
        let f = covering("short.bts", nt, 0.5, periodic);
        // Exactly the field's length fits.
        let ok = simulate(&t, &f, &run(10.0, false), &Progress::new()).unwrap();
        assert!(ok.warnings.is_empty(), "{:?}", ok.warnings);
        let e = simulate(&t, &f, &run(12.0, false), &Progress::new()).unwrap_err();
        assert!(matches!(e, AeroError::WindDoesNotFit { .. }), "{e}");
        assert_eq!(e.kind(), windtrain_core::ErrorKind::Input);
        let m = e.to_string();
        for want in [
            "short.bts",
            "covers 10 s",
            "t = 0 .. 12 s",
            kind,
            "wind_wrap",
        ] {
            assert!(m.contains(want), "{want} not in: {m}");
        }
    }
    // The reliability review's case: ID 7 with nt dt = 10 s is only 9.5 s of data; a 10 s run
    // would interpolate its last half step between the last sample and the first.
    let f = covering("id7.bts", 20, 0.5, false);
    let e = simulate(&t, &f, &run(10.0, false), &Progress::new()).unwrap_err();
    assert!(e.to_string().contains("covers 9.5 s"), "{e}");
    // A start time counts: 2 s + 9 s > 10 s.
    let f = covering("start.bts", 20, 0.5, true);
    let r = AeroRunConfig {
        start_time_s: 2.0,
        ..run(9.0, false)
    };
    let e = simulate(&t, &f, &r, &Progress::new()).unwrap_err();
    assert!(e.to_string().contains("t = 2 .. 11 s"), "{e}");
}

#[test]
fn wind_wrap_runs_on_with_a_warning() {
    let t = Turbine::paper().unwrap();
    for (periodic, seam) in [(true, false), (false, true)] {
        let f = covering("wrap.bts", 21, 0.5, periodic);
        let ts = simulate(&t, &f, &run(25.0, true), &Progress::new()).unwrap();
        assert_eq!(ts.len(), 501);
        assert_eq!(ts.warnings.len(), 1, "{:?}", ts.warnings);
        let w = &ts.warnings[0];
        assert!(
            w.contains("wrap.bts") && w.contains("wrapped in time"),
            "{w}"
        );
        assert_eq!(w.contains("jump"), seam, "{w}");
    }
}

#[test]
fn a_grid_that_does_not_cover_the_rotor_is_an_error_naming_the_missing_extent() {
    let t = Turbine::paper().unwrap();
    let r = rotor_query_box_m(&t);
    // Paper rotor: no cone, no tilt in the paper's model, so the box is +-r_max around the hub.
    let r_max = t.blade.r_m.iter().cloned().fold(0.0, f64::max);
    assert!((r.0[1] - r_max * t.cone_rad.cos()).abs() < 1e-9);
    // The reliability review's case: the paper rotor through a 20 x 20 m grid at the hub.
    let f = uniform_bts("small.bts", 21, 0.5, true, 20.0, 73.0);
    let e = simulate(&t, &f, &run(1.0, false), &Progress::new()).unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, AeroError::WindDoesNotFit { .. }), "{m}");
    for want in [
        "small.bts",
        "laterally",
        "vertically",
        "does not cover the rotor",
    ] {
        assert!(m.contains(want), "{want} not in: {m}");
    }
    // Wide enough but 10 m too high: only the vertical extent is missing.
    let f = uniform_bts("high.bts", 21, 0.5, true, 100.0, 53.0);
    let m = simulate(&t, &f, &run(1.0, false), &Progress::new())
        .unwrap_err()
        .to_string();
    assert!(m.contains("vertically") && !m.contains("laterally"), "{m}");
    // A grid exactly as wide as the queried box passes (the f32 header rounding is within the
    // 1 mm slack); 1 cm narrower does not.
    let w = 2.0 * r.0[1];
    let f = uniform_bts("exact.bts", 21, 0.5, true, w, t.hub_height_m - 0.5 * w);
    simulate(&t, &f, &run(1.0, false), &Progress::new()).unwrap();
    let f = uniform_bts(
        "narrow.bts",
        21,
        0.5,
        true,
        w - 0.01,
        t.hub_height_m - 0.5 * w,
    );
    assert!(simulate(&t, &f, &run(1.0, false), &Progress::new()).is_err());
}

#[test]
fn the_query_box_includes_cone_and_tilt() {
    // Independent check: sweep the azimuth and take the extremes of the element positions,
    // built from the frame of rotor.rs's module doc (e_r = -sin psi e_y + cos psi e_up, blade
    // axis b = cos(cone) e_r - sin(cone) n, n = (cos tilt, 0, -sin tilt)).
    let mut t = Turbine::paper().unwrap();
    t.tilt_rad = 5f64.to_radians();
    t.cone_rad = (-2.5f64).to_radians();
    let (st, ct) = t.tilt_rad.sin_cos();
    let (sc, cc) = t.cone_rad.sin_cos();
    let (mut ylo, mut yhi, mut zlo, mut zhi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &s in &t.blade.r_m {
        for k in 0..3600 {
            let psi = std::f64::consts::TAU * k as f64 / 3600.0;
            let e_r = [
                -psi.sin() * 0.0 + psi.cos() * st,
                -psi.sin(),
                psi.cos() * ct,
            ];
            let n = [ct, 0.0, -st];
            let b: Vec<f64> = (0..3).map(|i| cc * e_r[i] - sc * n[i]).collect();
            let (y, z) = (s * b[1], t.hub_height_m + s * b[2]);
            ylo = ylo.min(y);
            yhi = yhi.max(y);
            zlo = zlo.min(z);
            zhi = zhi.max(z);
        }
    }
    let (y, z) = rotor_query_box_m(&t);
    // 3600 azimuths resolve a cosine extreme to r (1 - cos(0.05 deg)) < 2e-5 m.
    for (a, b) in [(y[0], ylo), (y[1], yhi), (z[0], zlo), (z[1], zhi)] {
        assert!((a - b).abs() < 1e-4, "{a} vs {b}");
    }
}
