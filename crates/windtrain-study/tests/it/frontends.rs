//! The layer both front ends call: typed stage errors through the study, the one wind -> rotor
//! setup, the one scenario sweep (gear-only shortcut, per-case errors), additive progress and the
//! warnings channel.

use windtrain_core::{ErrorKind, HasKind, Progress, with_threads};
use windtrain_study::{
    InflowSource, Scenario, StudyError, SweepAxis, rotor_run, run_scenario, sweep_scenario,
};
use windtrain_wind::UniformInflow;

fn tiny() -> Scenario {
    let mut s = Scenario::default();
    s.simulation.duration_s = 1.0;
    s.simulation.transient_s = 0.3;
    s.wind.grid_ny = 8;
    s.wind.grid_nz = 8;
    s
}

#[test]
fn a_cancel_during_the_wind_or_the_aero_stage_stays_a_cancel() {
    let s = tiny();
    let p = Progress::new();
    p.cancel();
    // Cancelled inside wind synthesis.
    let e = rotor_run(&s, InflowSource::Generated, &p).unwrap_err();
    assert!(matches!(e, StudyError::Wind(_)), "{e:?}");
    assert_eq!(e.kind(), ErrorKind::Cancelled);
    // Cancelled inside the rotor's time marching (the wind is given, so the rotor is first).
    let inflow = UniformInflow { speed_m_s: 11.0 };
    let e = rotor_run(&s, InflowSource::Given(&inflow), &p).unwrap_err();
    assert!(matches!(e, StudyError::Aero(_)), "{e:?}");
    assert_eq!(e.kind(), ErrorKind::Cancelled);
    assert!(e.ends_a_sweep());
}

#[test]
fn the_generated_field_covers_a_late_start() {
    // `windtrain aero --set aero.start_time_s=10` once read a 2 s field from t = 10 s (wrapping
    // around the periodic field); the one setup covers start + duration plus two steps.
    let mut s = tiny();
    s.aero.start_time_s = 10.0;
    let p = Progress::new();
    let r = rotor_run(&s, InflowSource::Generated, &p).unwrap();
    let cfg = s.stage_configs().unwrap();
    let last = *r.series.time_s.last().unwrap();
    assert!((last - 11.0).abs() < 1e-9, "{last}");
    assert!(cfg.wind.duration_s >= last + cfg.wind.dt_s, "{cfg:?}");
    // Progress adds up across the two stages (wind lines + rotor steps), and done never passes
    // the total.
    assert!(p.total() > r.series.len() as u64);
    assert_eq!(p.done(), p.total());
}

#[test]
fn gear_only_sweep_equals_single_runs_and_records_failed_cases() {
    let mut s = tiny();
    // A face width of the user's own (the paper's Table 2 stiffness with the paper's default
    // geometry gives no ISO 6336 warning): its stiffness check is the warning followed below.
    s.gearbox.helix_face_width_m = 0.1;
    let axes = vec![SweepAxis {
        parameter: "gearbox.sun_support_n_per_m".into(),
        values: vec![1e7, 1e9, -1.0],
    }];
    let p = Progress::new();
    let sw = with_threads(Some(2), || sweep_scenario(&s, &axes, None, false, &p)).unwrap();
    assert!(sw.gear_only);
    // The shortcut (wind and rotor once) gives the numbers of a full run per case, bit for bit:
    // the gearbox does not enter the wind or rotor stages.
    for (i, k) in [1e7, 1e9].into_iter().enumerate() {
        let mut one = s.clone();
        one.gearbox.sun_support_n_per_m = k;
        let r = run_scenario(&one, &Progress::new()).unwrap();
        let row = sw.rows[i].summary.as_ref().unwrap();
        assert_eq!(row.load_sharing, r.load_sharing);
    }
    // A negative stiffness is refused for that case only, with the field named.
    let failures = sw.failures();
    assert_eq!(failures.len(), 1);
    assert_eq!(failures[0].0, 2);
    assert!(
        failures[0].1.contains("sun_support_n_per_m"),
        "{failures:?}"
    );
    assert!(sw.load_sharing()[2].is_none());
    // The gearbox's ISO 6336 check travels with the result, once however many cases.
    assert!(!sw.warnings.is_empty());
    let mut seen = sw.warnings.clone();
    seen.dedup();
    assert_eq!(seen.len(), sw.warnings.len());
}
