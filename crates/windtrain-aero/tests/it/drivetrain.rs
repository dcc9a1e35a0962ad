//! Drivetrain presets against their sources: the NREL 5 MW rotor inertia recomputed from the
//! ElastoDyn blade file's mass distribution, the total inertia against ROSCO's own `WE_Jtot`, the
//! ElastoDyn/ServoDyn scalars, and the config overrides with their messages.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::discon::Discon;
use windtrain_aero::turbine::NREL5MW_BLADE_INERTIA_KG_M2;
use windtrain_aero::{Drivetrain, DrivetrainConfig, Turbine, TurbineConfig};

const BLADE: &str = include_str!("../../../../data/turbines/nrel5mw/NRELOffshrBsline5MW_Blade.dat");
const ELASTODYN: &str =
    include_str!("../../../../data/turbines/nrel5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat");

fn value(text: &str, key: &str) -> f64 {
    text.lines()
        .find(|l| l.split_whitespace().nth(1) == Some(key))
        .and_then(|l| l.split_whitespace().next())
        .and_then(|w| w.parse().ok())
        .expect(key)
}

#[test]
fn nrel5mw_rotor_inertia_follows_from_the_blade_file() {
    // I = integral of m(r) r^2 dr about the rotor axis, r = HubRad + BlFract (TipRad - HubRad),
    // trapezoid rule over the file's stations, mass density times AdjBlMs
    let adj = value(BLADE, "AdjBlMs");
    let n = value(BLADE, "NBlInpSt") as usize;
    let lines: Vec<&str> = BLADE.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.split_whitespace().next() == Some("BlFract"))
        .unwrap()
        + 2;
    let (hub, tip) = (value(ELASTODYN, "HubRad"), value(ELASTODYN, "TipRad"));
    let rows: Vec<(f64, f64)> = lines[start..start + n]
        .iter()
        .map(|l| {
            let w: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            (hub + w[0] * (tip - hub), w[2] * adj)
        })
        .collect();
    let mut i = 0.0;
    for k in 0..n - 1 {
        let (r0, m0) = rows[k];
        let (r1, m1) = rows[k + 1];
        i += 0.5 * (m0 * r0 * r0 + m1 * r1 * r1) * (r1 - r0);
    }
    println!("blade inertia about the rotor axis {i:.1} kg m^2");
    // the constant is this number rounded to 1 kg m^2
    assert!((i - NREL5MW_BLADE_INERTIA_KG_M2).abs() < 1.0);
    let d = Drivetrain::nrel5mw();
    assert_eq!(d.generator_inertia_kg_m2, value(ELASTODYN, "GenIner"));
    assert_eq!(d.gearbox_ratio, value(ELASTODYN, "GBRatio"));
    assert_eq!(d.gearbox_efficiency, value(ELASTODYN, "GBoxEff") / 100.0);
    // the preset's rotor inertia is ElastoDyn's element sum (BldNodes = 17 element centres, not
    // the trapezoid over the input stations): 0.3 % above the trapezoid value
    let trapezoid = 3.0 * NREL5MW_BLADE_INERTIA_KG_M2 + value(ELASTODYN, "HubIner");
    assert!((d.rotor_inertia_kg_m2 / trapezoid - 1.0).abs() < 0.005);
}

#[test]
fn nrel5mw_total_inertia_and_ratings_agree_with_the_discon_file() {
    let d = Drivetrain::nrel5mw();
    let discon = Discon::nrel5mw().unwrap();
    let jtot = discon.number("WE_Jtot").unwrap();
    let j = d.lss_inertia_kg_m2();
    println!("J {j:.0} kg m^2, ROSCO WE_Jtot {jtot:.0}");
    // ROSCO's WE_Jtot is ElastoDyn's rotor inertia (its summary file) plus 97^2 GenIner, to the
    // 12 digits of the file
    assert!((j / jtot - 1.0).abs() < 1e-11);
    assert_eq!(d.gearbox_ratio, discon.number("WE_GearboxRatio").unwrap());
    assert_eq!(d.rated_power_w, discon.number("VS_RtPwr").unwrap());
    assert!((d.generator_efficiency * 100.0 - discon.number("VS_GenEff").unwrap()).abs() < 1e-12);
    let rated_gen = d.rated_rotor_speed_rpm * std::f64::consts::PI / 30.0 * d.gearbox_ratio;
    // PC_RefSpd 122.90967 rad/s = 12.1 rpm x 97 to 7 digits
    assert!((rated_gen / discon.number("PC_RefSpd").unwrap() - 1.0).abs() < 1e-6);
}

#[test]
fn drivetrain_overrides_apply_and_bad_values_are_named() {
    let c = TurbineConfig {
        drivetrain: DrivetrainConfig {
            gearbox_ratio: Some(6.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let t = c.to_turbine().unwrap();
    let d = t.drivetrain.unwrap();
    assert_eq!(d.gearbox_ratio, 6.0);
    assert_eq!(d.rated_power_w, Drivetrain::paper().rated_power_w);
    let c = TurbineConfig {
        drivetrain: DrivetrainConfig {
            generator_efficiency: Some(1.5),
            ..Default::default()
        },
        ..Default::default()
    };
    let e = c.to_turbine().unwrap_err().to_string();
    assert!(
        e.contains("drivetrain.generator_efficiency") && e.contains("1.5"),
        "{e}"
    );
    // the paper preset: 5.727 is the paper's planetary ratio
    assert_eq!(
        Turbine::paper().unwrap().drivetrain.unwrap().gearbox_ratio,
        5.727
    );
}

#[test]
fn control_config_reads_from_toml() {
    let text = "dt_s = 0.02\n[control]\nmode = \"fixed-speed-pitch\"\ninitial_pitch_deg = 3.0\n\
                [control.fixed_speed]\nmax_pitch_rate_deg_s = 5.0\n";
    let r: windtrain_aero::AeroRunConfig =
        windtrain_core::from_str_strict(text, windtrain_core::ConfigFormat::Toml).unwrap();
    assert_eq!(r.control.mode, windtrain_aero::ControlMode::FixedSpeedPitch);
    assert_eq!(r.control.initial_pitch_deg, Some(3.0));
    assert_eq!(r.control.fixed_speed.max_pitch_rate_deg_s, 5.0);
    let bad = "[control]\nmode = \"fixed-speed-pitch\"\nunknown = 1\n";
    assert!(
        windtrain_core::from_str_strict::<windtrain_aero::AeroRunConfig>(
            bad,
            windtrain_core::ConfigFormat::Toml
        )
        .is_err()
    );
}
