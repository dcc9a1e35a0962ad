//! The study's wind -> rotor setup and the wind checks: a given field that does not cover the
//! rotor is refused through `rotor_run` (the path of `windtrain aero --wind` and Python), and the
//! wind stage's warnings (sigma_u below target, `wind.scale_iec`) reach `RotorRun.warnings` and
//! `RunResult.warnings` under the section `wind`.
#![allow(clippy::unwrap_used)]

use windtrain_core::{ErrorKind, HasKind, Progress};
use windtrain_gear::GearIntegrator;
use windtrain_study::{InflowSource, Scenario, rotor_run, run_scenario};
use windtrain_wind::io::bts::{encode_bts, read_bts_bytes};
use windtrain_wind::{Grid, IecClass, ScaleIec, SpectrumModel, TurbulenceLevel};

fn tiny() -> Scenario {
    let mut s = Scenario::default();
    s.simulation.duration_s = 1.0;
    s.simulation.transient_s = 0.3;
    s.wind.grid_ny = 8;
    s.wind.grid_nz = 8;
    s.wind.spectrum = SpectrumModel::Iec;
    s.wind.turbulence_level = TurbulenceLevel::IecClass { class: IecClass::A };
    s
}

#[test]
fn a_given_field_smaller_than_the_rotor_is_an_input_error_naming_the_file() {
    let grid = Grid {
        y_m: vec![-10.0, 0.0, 10.0],
        z_m: vec![73.0, 83.0, 93.0],
        dt_s: 0.5,
        nt: 10,
    };
    let mut data = vec![0.0_f32; 3 * 10 * 9];
    data[..90].iter_mut().for_each(|v| *v = 11.0);
    let f = read_bts_bytes(&encode_bts(&grid, &data, 11.0, 83.0, true, ""), "b33.bts").unwrap();
    let e = rotor_run(&tiny(), InflowSource::Given(&f), &Progress::new()).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Input);
    let m = e.to_string();
    assert!(
        m.contains("b33.bts") && m.contains("does not cover the rotor"),
        "{m}"
    );
}

/// A 60 s case (the shortest field that carries the shortfall warning), kept cheap by the coarse
/// grid and the exact gear integrator.
fn minute() -> Scenario {
    let mut s = tiny();
    s.simulation.duration_s = 60.0;
    s.simulation.transient_s = 1.0;
    s.gear_solver.integrator = GearIntegrator::Exact;
    s
}

#[test]
fn wind_warnings_reach_the_rotor_run_and_the_run_result() {
    // Seed 1's 60 s class A field lacks the variance below 1/60 Hz: well below the target.
    let s = minute();
    let r = rotor_run(&s, InflowSource::Generated, &Progress::new()).unwrap();
    let wind: Vec<_> = r.warnings.iter().filter(|w| w.section == "wind").collect();
    assert_eq!(wind.len(), 1, "{:?}", r.warnings);
    assert!(wind[0].message.contains("scale_iec"), "{}", wind[0]);
    let rr = run_scenario(&s, &Progress::new()).unwrap();
    assert!(
        rr.warnings.iter().any(|w| w == wind[0]),
        "{:?}",
        rr.warnings
    );
    // Scaled to the target at the hub: no wind warning.
    let mut scaled = minute();
    scaled.wind.scale_iec = ScaleIec::Hub;
    let r = rotor_run(&scaled, InflowSource::Generated, &Progress::new()).unwrap();
    assert!(
        r.warnings.iter().all(|w| w.section != "wind"),
        "{:?}",
        r.warnings
    );
}
