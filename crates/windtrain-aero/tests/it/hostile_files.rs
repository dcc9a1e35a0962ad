//! Input files that lie: counts far beyond the file, column indices outside the row, a rotor speed
//! that is not a speed, angles that are not angles. Each must be a typed error naming the file and
//! line (or a NaN the caller reports), never an allocation abort or a panic (reliability review,
//! defects 1, 2 and 11).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use windtrain_aero::files::{load_fst, parse_aerodyn_blade, parse_airfoil_info};
use windtrain_aero::{AeroError, Polar};

fn data(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/turbines")
        .join(p)
}

/// A copy of the NREL 5 MW deck in a scratch folder with one file edited by `edit`.
fn deck_with(name: &str, file: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let src = data("nrel5mw");
    let dst = std::env::temp_dir().join(format!("windtrain-hostile-{}-{name}", std::process::id()));
    std::fs::create_dir_all(dst.join("Airfoils")).unwrap();
    for entry in std::fs::read_dir(&src)
        .unwrap()
        .chain(std::fs::read_dir(src.join("Airfoils")).unwrap())
    {
        let p = entry.unwrap().path();
        if p.is_file() {
            let rel = p.strip_prefix(&src).unwrap();
            std::fs::copy(&p, dst.join(rel)).unwrap();
        }
    }
    let target = dst.join(file);
    let text = std::fs::read_to_string(&target).unwrap();
    std::fs::write(&target, edit(&text)).unwrap();
    dst.join("NREL-5MW.fst")
}

/// Replace the value in front of `key` on its line (OpenFAST's "value key - comment" layout).
fn set_value(text: &str, key: &str, value: &str) -> String {
    text.lines()
        .map(|l| {
            let mut words = l.split_whitespace();
            match (words.next(), words.next()) {
                (Some(_), Some(k)) if k == key => {
                    let rest: Vec<&str> = words.collect();
                    format!("{value} {key} {}", rest.join(" "))
                }
                _ => l.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_huge_node_count_is_an_error_not_an_abort() {
    let text = "header\n99999999999999999 NumBlNds - count\nBlSpn a b\n(m) - -\n0 0 0 0 0 3 1\n";
    let e = parse_aerodyn_blade(text, "blade.dat").unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, AeroError::Parse { .. }), "{msg}");
    assert!(
        msg.contains("blade.dat") && msg.contains("NumBlNds"),
        "{msg}"
    );
}

#[test]
fn a_huge_angle_count_is_an_error_not_an_abort() {
    let text = "99999999999999 NumAlf - rows\n-180 0 0.1\n180 0 0.1\n";
    let e = parse_airfoil_info(text, "af.dat", [1, 2, 3]).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("af.dat") && msg.contains("NumAlf"), "{msg}");
}

#[test]
fn column_zero_is_refused_with_the_key_named() {
    let fst = deck_with("incol0", "NRELOffshrBsline5MW_Onshore_AeroDyn15.dat", |t| {
        set_value(t, "InCol_Cl", "0")
    });
    let msg = load_fst(&fst).unwrap_err().to_string();
    assert!(msg.contains("InCol_Cl") && msg.contains("from 1"), "{msg}");
}

#[test]
fn a_column_beyond_the_row_is_refused_with_file_and_line() {
    let fst = deck_with("incol9", "NRELOffshrBsline5MW_Onshore_AeroDyn15.dat", |t| {
        set_value(t, "InCol_Cd", "9")
    });
    let msg = load_fst(&fst).unwrap_err().to_string();
    assert!(msg.contains("column 9"), "{msg}");
}

#[test]
fn a_rotor_speed_that_is_not_a_speed_is_refused() {
    for bad in ["nan", "-5", "inf"] {
        let fst = deck_with(
            &format!("rpm{bad}"),
            "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat",
            |t| set_value(t, "RotSpeed", bad),
        );
        let msg = load_fst(&fst).unwrap_err().to_string();
        assert!(
            msg.contains("RotSpeed") && msg.contains("ElastoDyn"),
            "{bad}: {msg}"
        );
    }
}

#[test]
fn a_non_finite_angle_of_attack_gives_nan_coefficients() {
    let p = Polar::new(
        "flat",
        vec![-std::f64::consts::PI, 0.0, std::f64::consts::PI - 1e-9],
        vec![0.0, 0.5, 0.0],
        vec![0.01, 0.01, 0.01],
    )
    .unwrap();
    for a in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (cl, cd) = p.coefficients(a);
        assert!(cl.is_nan() && cd.is_nan(), "{a}: {cl} {cd}");
    }
}

/// Reliability probe D22: a negative tip radius names TipRad (it said "no blade elements").
#[test]
fn a_negative_tip_radius_names_tipradius() {
    let fst = deck_with("tipneg", "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", |t| {
        set_value(t, "TipRad", "-63")
    });
    let e = load_fst(&fst).unwrap_err().to_string();
    assert!(e.contains("TipRad") && e.contains("ElastoDyn"), "{e}");
}
