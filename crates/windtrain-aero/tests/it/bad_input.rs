//! Bad input gives typed errors that name the problem, never a panic or a silent NaN.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::{
    AeroError, AeroRunConfig, OperatingPoint, Turbine, TurbineConfig, simulate, steady_point,
};
use windtrain_core::Inflow;
use windtrain_core::Progress;

struct NanBelow {
    z_m: f64,
    t_s: f64,
}

impl Inflow for NanBelow {
    fn velocity(&self, _y: f64, z: f64, t: f64) -> [f64; 3] {
        if z < self.z_m && t >= self.t_s {
            [f64::NAN, 0.0, 0.0]
        } else {
            [10.0, 0.0, 0.0]
        }
    }
    fn hub_mean_speed_m_s(&self) -> f64 {
        10.0
    }
}

#[test]
fn nan_in_the_inflow_is_reported_with_time_and_position() {
    let t = Turbine::paper().unwrap();
    let run = AeroRunConfig {
        dt_s: 0.1,
        duration_s: 5.0,
        ..Default::default()
    };
    let e = simulate(
        &t,
        &NanBelow {
            z_m: 50.0,
            t_s: 1.0,
        },
        &run,
        &Progress::new(),
    )
    .unwrap_err();
    match &e {
        AeroError::NonFiniteInflow { t_s, z_m, .. } => {
            assert!(*t_s >= 1.0 && *z_m < 50.0);
        }
        other => panic!("wrong error {other}"),
    }
    assert!(e.to_string().contains("not finite at t ="), "{e}");
}

#[test]
fn geometry_and_operating_point_errors() {
    let good = Turbine::paper().unwrap();
    let mut t = good.clone();
    t.hub_radius_m = 40.0;
    assert!(
        t.validate()
            .unwrap_err()
            .to_string()
            .contains("hub_radius_m")
    );
    let mut t = good.clone();
    t.tip_radius_m = -1.0;
    assert!(t.validate().is_err());
    // A hub lower than the rotor radius would send the tip through the ground (review TT01).
    let mut t = good.clone();
    t.hub_height_m = 30.0;
    let e = t.validate().unwrap_err().to_string();
    assert!(e.contains("hub_height_m") && e.contains("ground"), "{e}");
    // A tip inside the hub is named as such, not as misplaced elements (review TT04).
    let mut t = good.clone();
    t.tip_radius_m = 1.0;
    let e = t
        .blade
        .validate(t.hub_radius_m, t.tip_radius_m)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("tip_radius_m") && e.contains("hub_radius_m"),
        "{e}"
    );
    let mut t = good.clone();
    t.blade.chord_m[3] = 0.0;
    assert!(t.validate().unwrap_err().to_string().contains("chord"));
    let mut t = good.clone();
    t.blade.polar_index[2] = 9;
    assert!(
        t.validate()
            .unwrap_err()
            .to_string()
            .contains("polar 9 missing")
    );
    let mut t = good.clone();
    t.rotor_speed_rpm = 0.0;
    assert!(
        t.validate()
            .unwrap_err()
            .to_string()
            .contains("rotor_speed_rpm")
    );
    for (v, rpm, pitch) in [(0.0, 11.0, 0.0), (10.0, -1.0, 0.0), (10.0, 11.0, 2.0)] {
        let op = OperatingPoint {
            wind_speed_m_s: v,
            rotor_speed_rpm: rpm,
            pitch_rad: pitch,
        };
        assert!(matches!(
            steady_point(&good, &op),
            Err(AeroError::OperatingPoint(_))
        ));
    }
    let c = TurbineConfig {
        kind: "/nonexistent/turbine.fst".into(),
        ..Default::default()
    };
    let e = c.to_turbine().unwrap_err().to_string();
    assert!(e.contains("/nonexistent/turbine.fst"), "{e}");
}

#[test]
fn reversed_and_zero_wind_do_not_produce_nan() {
    // wind from behind and calm: every element reports a fallback, loads stay finite
    let t = Turbine::paper().unwrap();
    for v in [-5.0, 0.0] {
        let run = AeroRunConfig {
            dt_s: 0.1,
            duration_s: 1.0,
            ..Default::default()
        };
        let ts = simulate(
            &t,
            &windtrain_core::UniformInflow { speed_m_s: v },
            &run,
            &Progress::new(),
        )
        .unwrap();
        assert!(ts.hub_torque_n_m.iter().all(|q| q.is_finite()));
        assert!(
            ts.n_fallback.iter().all(|&n| n == 57),
            "{:?}",
            ts.n_fallback
        );
    }
}
