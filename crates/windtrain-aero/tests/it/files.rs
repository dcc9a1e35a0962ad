//! Turbine files from disk: the unchanged NREL 5 MW OpenFAST deck, the project's TOML turbine
//! (inline blade with CSV polars, and AeroDyn blade + AirfoilInfo polars), and parse errors that
//! name the file and the line.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use windtrain_aero::files::{load_turbine_file, load_turbine_toml};
use windtrain_aero::{OperatingPoint, Turbine, steady_point};

fn data(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/turbines")
        .join(p)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "windtrain-aero-files-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn deck_on_disk_equals_the_embedded_one() {
    let disk = load_turbine_file(&data("nrel5mw/NREL-5MW.fst")).unwrap();
    let emb = Turbine::nrel5mw().unwrap();
    assert_eq!(disk.blade, emb.blade);
    assert_eq!(disk.hub_height_m, emb.hub_height_m);
    assert_eq!(disk.tilt_rad, emb.tilt_rad);
}

#[test]
fn toml_turbine_with_inline_blade_reproduces_the_paper_rotor() {
    // the paper rotor written as a TOML description must give the same steady point
    let p = Turbine::paper().unwrap();
    let d = scratch("inline");
    let f = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.17e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let polars = ["naca63421.csv", "naca63418.csv", "naca63415.csv"]
        .iter()
        .map(|n| format!("\"{}\"", data("paper").join(n).display()))
        .collect::<Vec<_>>()
        .join(", ");
    let text = format!(
        "name = \"paper-toml\"\nprovenance = \"test\"\nn_blades = 3\nhub_radius_m = 1.5\n\
         tip_radius_m = 38.75\nhub_height_m = 83.0\noverhang_m = 3.3\nrotor_speed_rpm = 11.0\n\
         polar_files = [{polars}]\nr_m = [{}]\nchord_m = [{}]\ntwist_deg = [{}]\npolar = [{}]\n",
        f(&p.blade.r_m),
        f(&p.blade.chord_m),
        f(&p.blade
            .twist_rad
            .iter()
            .map(|t| t.to_degrees())
            .collect::<Vec<_>>()),
        p.blade
            .polar_index
            .iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let path = d.join("paper.toml");
    std::fs::write(&path, text).unwrap();
    let t = load_turbine_toml(&path).unwrap();
    let op = OperatingPoint {
        wind_speed_m_s: 12.0,
        rotor_speed_rpm: 11.0,
        pitch_rad: 0.0,
    };
    let (a, b) = (
        steady_point(&p, &op).unwrap(),
        steady_point(&t, &op).unwrap(),
    );
    // twist round-trips through degrees: relative 1e-12
    assert!(
        (a.power_w - b.power_w).abs() < 1e-9 * a.power_w,
        "{} {}",
        a.power_w,
        b.power_w
    );
}

#[test]
fn toml_turbine_pointing_at_aerodyn_files() {
    let d = scratch("aerodyn");
    let base = data("nrel5mw");
    let afs = [
        "Cylinder1",
        "Cylinder2",
        "DU40_A17",
        "DU35_A17",
        "DU30_A17",
        "DU25_A17",
        "DU21_A17",
        "NACA64_A17",
    ]
    .iter()
    .map(|n| {
        format!(
            "\"{}\"",
            base.join("Airfoils").join(format!("{n}.dat")).display()
        )
    })
    .collect::<Vec<_>>()
    .join(", ");
    let text = format!(
        "name = \"5mw\"\nn_blades = 3\nhub_radius_m = 1.5\ntip_radius_m = 63.0\nhub_height_m = 90.0\n\
         rotor_speed_rpm = 12.1\npolar_files = [{afs}]\naerodyn_blade_file = \"{}\"\n",
        base.join("NRELOffshrBsline5MW_AeroDyn_blade.dat").display()
    );
    let path = d.join("5mw.toml");
    std::fs::write(&path, text).unwrap();
    let t = load_turbine_toml(&path).unwrap();
    assert_eq!(t.blade, Turbine::nrel5mw().unwrap().blade);
}

#[test]
fn toml_errors_name_file_and_line() {
    let d = scratch("bad");
    let path = d.join("bad.toml");
    std::fs::write(
        &path,
        "name = \"x\"\nn_blades = 3\nhub_radius_m = \"big\"\n",
    )
    .unwrap();
    let e = load_turbine_toml(&path).unwrap_err().to_string();
    assert!(e.contains("bad.toml:3"), "{e}");
    std::fs::write(
        &path,
        "name = \"x\"\nn_blades = 3\nhub_radius_m = 1.5\ntip_radius_m = 40\nhub_height_m = 80\n\
         rotor_speed_rpm = 10\npolar_files = [\"missing.csv\"]\nr_m = [10]\nchord_m = [1]\n\
         twist_deg = [0]\npolar = [0]\n",
    )
    .unwrap();
    let e = load_turbine_toml(&path).unwrap_err().to_string();
    assert!(e.contains("missing.csv"), "{e}");
}
