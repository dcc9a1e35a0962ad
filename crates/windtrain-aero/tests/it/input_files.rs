//! Input files through the whole loader (reliability review, second round): a rotor speed from a
//! deck or a turbine TOML gets the bound of `--rpm` (defect 6); a FIFO or a folder given as any
//! deck, blade, airfoil or DISCON file is refused at once naming it (defect 11); Latin-1 bytes in
//! comments read (defect 19); a one-node blade names the blade file and `NumBlNds` (defect 18).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::time::Duration;

use windtrain_aero::discon::Discon;
use windtrain_aero::files::{load_fst, load_turbine_file};
use windtrain_aero::turbine::{MAX_ROTOR_SPEED_RPM, check_rotor_speed_rpm};
use windtrain_aero::{Turbine, TurbineConfig};

const ED: &str = "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat";
const AIRFOILS: [&str; 8] = [
    "Cylinder1.dat",
    "Cylinder2.dat",
    "DU40_A17.dat",
    "DU35_A17.dat",
    "DU30_A17.dat",
    "DU25_A17.dat",
    "DU21_A17.dat",
    "NACA64_A17.dat",
];

/// A fresh copy of the NREL 5 MW deck (and its DISCON.IN) in a scratch folder.
fn deck(name: &str) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/turbines/nrel5mw");
    let dst = std::env::temp_dir().join(format!("windtrain-inputs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dst);
    std::fs::create_dir_all(dst.join("Airfoils")).unwrap();
    for entry in std::fs::read_dir(&src)
        .unwrap()
        .chain(std::fs::read_dir(src.join("Airfoils")).unwrap())
    {
        let p = entry.unwrap().path();
        if p.is_file() {
            std::fs::copy(&p, dst.join(p.strip_prefix(&src).unwrap())).unwrap();
        }
    }
    dst
}

/// Replace the value of the line `value key ...` in `file` of `dir`.
fn set_value(dir: &Path, file: &str, key: &str, value: &str) {
    let p = dir.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    let out: Vec<String> = text
        .lines()
        .map(|l| match l.split_whitespace().nth(1) {
            Some(k) if k == key => format!("{value} {key} - edited"),
            _ => l.to_string(),
        })
        .collect();
    std::fs::write(&p, out.join("\n")).unwrap();
}

/// Run `f` on a thread; a call that does not return within 10 s fails the test (a FIFO blocked
/// `open` forever).
fn within_10_s<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(10))
        .expect("the reader blocked")
}

fn mkfifo(p: &Path) {
    let _ = std::fs::remove_file(p);
    let ok = std::process::Command::new("mkfifo").arg(p).status();
    assert!(matches!(ok, Ok(s) if s.success()), "mkfifo {}", p.display());
}

/// ElastoDyn `RotSpeed = 1e6` ran with Cp -4.3e13 while `--rpm 1e6` was refused: the same
/// bound, named in the ElastoDyn file with its line; the largest allowed speed still loads.
#[test]
fn a_deck_rotor_speed_gets_the_bound_of_rpm() {
    let d = deck("rotspeed");
    set_value(&d, ED, "RotSpeed", "1e6");
    let e = load_fst(&d.join("NREL-5MW.fst")).unwrap_err().to_string();
    let flag = check_rotor_speed_rpm("RotSpeed", 1e6)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(ED) && e.contains("RotSpeed") && e.ends_with(&flag),
        "{e}"
    );
    let line = std::fs::read_to_string(d.join(ED))
        .unwrap()
        .lines()
        .position(|l| l.contains("RotSpeed"))
        .unwrap()
        + 1;
    assert!(e.contains(&format!("{ED}:{line}:")), "{e}");
    set_value(&d, ED, "RotSpeed", &MAX_ROTOR_SPEED_RPM.to_string());
    assert_eq!(
        load_fst(&d.join("NREL-5MW.fst")).unwrap().rotor_speed_rpm,
        100.0
    );
    // the configuration's bound is the same function
    let c = TurbineConfig {
        rotor_speed_rpm: Some(100.5),
        ..TurbineConfig::default()
    };
    use windtrain_core::Validate;
    assert!(
        c.validate()
            .unwrap_err()
            .to_string()
            .contains("[0.001, 100] rpm")
    );
}

/// A turbine TOML with `rotor_speed_rpm = 1e6` is refused naming the file, line and field; a
/// turbine built in code with that speed fails its own validation.
#[test]
fn a_turbine_toml_rotor_speed_gets_the_bound_of_rpm() {
    let d = deck("toml-rpm");
    let polars: Vec<String> = AIRFOILS
        .iter()
        .map(|a| format!("\"Airfoils/{a}\""))
        .collect();
    let toml = format!(
        "name = \"t\"\nn_blades = 3\nhub_radius_m = 1.5\ntip_radius_m = 63.0\n\
         hub_height_m = 90.0\nrotor_speed_rpm = 1e6\npolar_files = [{}]\n\
         aerodyn_blade_file = \"NRELOffshrBsline5MW_AeroDyn_blade.dat\"\n",
        polars.join(", ")
    );
    let p = d.join("t.toml");
    std::fs::write(&p, &toml).unwrap();
    let e = load_turbine_file(&p).unwrap_err().to_string();
    assert!(
        e.contains("t.toml:6:")
            && e.contains("rotor_speed_rpm = 1000000")
            && e.contains("[0.001, 100]"),
        "{e}"
    );
    std::fs::write(&p, toml.replace("1e6", "12.1")).unwrap();
    assert_eq!(load_turbine_file(&p).unwrap().rotor_speed_rpm, 12.1);
    let mut t = Turbine::nrel5mw().unwrap();
    t.rotor_speed_rpm = 1e6;
    assert!(
        t.validate()
            .unwrap_err()
            .to_string()
            .contains("rotor_speed_rpm")
    );
}

/// A FIFO as the `.fst`, the ElastoDyn file, an airfoil (`AFNames`), the blade file, or the
/// DISCON.IN: refused at once naming the file (each blocked forever in `open`); a folder too.
#[test]
fn a_fifo_or_a_folder_as_any_deck_file_is_refused_at_once() {
    for (k, file) in [
        "NREL-5MW.fst",
        ED,
        "Airfoils/DU40_A17.dat",
        "NRELOffshrBsline5MW_AeroDyn_blade.dat",
    ]
    .into_iter()
    .enumerate()
    {
        let d = deck(&format!("fifo{k}"));
        let target = d.join(file);
        mkfifo(&target);
        let fst = d.join("NREL-5MW.fst");
        let e = within_10_s(move || load_fst(&fst).map(|_| ()).unwrap_err().to_string());
        assert!(
            e.contains(file) && e.contains("FIFO") && e.contains("not a regular file"),
            "{file}: {e}"
        );
        std::fs::remove_file(&target).unwrap();
        std::fs::create_dir(&target).unwrap();
        let e = load_fst(&d.join("NREL-5MW.fst")).unwrap_err().to_string();
        assert!(e.contains(file) && e.contains("a folder"), "{file}: {e}");
    }
    let d = deck("fifo-discon");
    let p = d.join("DISCON.IN");
    mkfifo(&p);
    let p2 = p.clone();
    let e = within_10_s(move || Discon::read(&p2).unwrap_err().to_string());
    assert!(e.contains("DISCON.IN") && e.contains("FIFO"), "{e}");
    let e = Discon::read(Path::new("/dev/zero"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/dev/zero") && e.contains("character device"),
        "{e}"
    );
}

/// `Initial or fixed rotor speed é` with é in Latin-1 (0xE9) in an ElastoDyn comment, and a
/// CP1252 `°` in an airfoil comment: the deck reads, and gives the turbine of the intact deck.
#[test]
fn latin1_bytes_in_deck_comments_read() {
    let d = deck("latin1");
    for (file, extra) in [
        (ED, &b"! Initial or fixed rotor speed \xe9\n"[..]),
        ("Airfoils/DU40_A17.dat", &b"! 20 \xb0C\n"[..]),
    ] {
        let p = d.join(file);
        let mut bytes = std::fs::read(&p).unwrap();
        bytes.splice(0..0, extra.iter().copied());
        std::fs::write(&p, bytes).unwrap();
    }
    let t = load_fst(&d.join("NREL-5MW.fst")).unwrap();
    let intact = load_fst(&deck("latin1-intact").join("NREL-5MW.fst")).unwrap();
    assert_eq!(t.blade, intact.blade);
    assert_eq!(t.rotor_speed_rpm, intact.rotor_speed_rpm);
}

/// `NumBlNds = 1` was reported as `NREL-5MW.fst:0: blade: no blade elements`.
#[test]
fn a_one_node_blade_names_the_blade_file_and_numblnds() {
    let d = deck("onenode");
    let blade = "NRELOffshrBsline5MW_AeroDyn_blade.dat";
    set_value(&d, blade, "NumBlNds", "1");
    let e = load_fst(&d.join("NREL-5MW.fst")).unwrap_err().to_string();
    assert!(e.contains(blade) && e.contains("NumBlNds = 1"), "{e}");
}
