//! `DISCON.IN` checked as a whole (reliability review, defects 1, 13, 19): entries each valid
//! alone but inconsistent together are refused naming the file, both entries and their lines; a
//! duplicated entry is refused naming both lines; Latin-1 bytes in comments read. And the
//! controller, stepped on files at the edge of what validates, never panics and keeps its
//! commands inside the file's limits.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::control::{RoscoController, RoscoParams};
use windtrain_aero::discon::{Discon, NREL5MW_DISCON};

/// The shipped file with entry `name`'s value text replaced by `value`.
fn set(text: &str, name: &str, value: &str) -> String {
    let mut found = false;
    let out: String = text
        .lines()
        .map(|l| {
            let key = l
                .split_once('!')
                .and_then(|(_, r)| r.split_whitespace().next());
            if key == Some(name) && !l.trim_start().starts_with('!') {
                found = true;
                let rest = &l[l.find('!').unwrap()..];
                format!("{value}   {rest}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    assert!(found, "{name} not in the file");
    out
}

fn edit(edits: &[(&str, &str)]) -> String {
    edits
        .iter()
        .fold(NREL5MW_DISCON.to_string(), |t, (n, v)| set(&t, n, v))
}

fn line_of(name: &str) -> usize {
    Discon::nrel5mw().unwrap().line(name)
}

/// Edits of the shipped file, and the two entries the error must name.
type Case<'a> = (Vec<(&'a str, &'a str)>, &'a str, &'a str);

fn refused(edits: &[(&str, &str)]) -> String {
    let d = Discon::parse(&edit(edits), "d.IN").unwrap();
    RoscoParams::from_discon(&d).unwrap_err().to_string()
}

/// Every pair the controller holds a value between, inverted: refused with the file, both
/// entries and both lines (these panicked with `min > max` in `f64::clamp`).
#[test]
fn inconsistent_pairs_are_refused_naming_both_entries_and_lines() {
    let all_two = vec!["2.0"; 60].join(" ");
    let cases: Vec<Case> = vec![
        (vec![("VS_MinOMSpd", "123.0")], "VS_MinOMSpd", "VS_RefSpd"),
        (vec![("VS_MinOMSpd", "1e6")], "VS_MinOMSpd", "VS_RefSpd"),
        (vec![("VS_MinTq", "1.0e6")], "VS_MinTq", "VS_MaxTq"),
        (
            vec![("PS_BldPitchMin", &all_two)],
            "PS_BldPitchMin",
            "PC_MaxPit",
        ),
        (vec![("PC_FinePit", "2.0")], "PC_FinePit", "PC_MaxPit"),
        (
            vec![("VS_ConstPower", "0"), ("VS_MinTq", "45000")],
            "VS_MinTq",
            "VS_RtTq",
        ),
        (
            vec![("VS_ControlMode", "1"), ("VS_MinTq", "3000")],
            "VS_MinTq",
            "VS_MinOMSpd",
        ),
        (
            vec![("VS_ControlMode", "1"), ("VS_ArSatTq", "30000")],
            "VS_ArSatTq",
            "VS_RefSpd",
        ),
    ];
    for (edits, a, b) in cases {
        let e = refused(&edits);
        let (la, lb) = (line_of(a), line_of(b));
        assert!(
            e.starts_with(&format!("d.IN:{la}:"))
                && e.contains(a)
                && e.contains(b)
                && e.contains(&format!("line {la}"))
                && e.contains(&format!("line {lb}")),
            "{edits:?}: {e}"
        );
    }
    let e = refused(&[("PC_MinPit", "1.6")]);
    let (lmax, lmin) = (line_of("PC_MaxPit"), line_of("PC_MinPit"));
    assert!(
        e.contains(&format!("line {lmax}")) && e.contains(&format!("line {lmin}")),
        "{e}"
    );
    let e = refused(&[("VS_MinOMSpd", "-1")]);
    assert!(e.contains("VS_MinOMSpd = -1"), "{e}");
}

/// ROSCO stops at a repeated entry; windtrain took the last copy (mean power 2.91 MW instead
/// of 5.40 MW in the review's probe DC-dup).
#[test]
fn a_duplicated_entry_is_refused_naming_both_lines() {
    let first = line_of("VS_RtPwr");
    let text: String = NREL5MW_DISCON
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == first {
                format!("{l}\n2.50000e+06         ! VS_RtPwr - a second copy\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let e = Discon::parse(&text, "dup.IN").unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("dup.IN:{}:", first + 1))
            && e.contains("VS_RtPwr")
            && e.contains(&format!("line {first}"))
            && e.contains(&format!("line {}", first + 1)),
        "{e}"
    );
}

/// A CP1252 `°` (0xB0) in a comment (the review's `printf '! 12 \xb0C\n' >> DISCON.IN`) reads,
/// with the same entries as the file without it.
#[test]
fn latin1_bytes_in_comments_read() {
    let dir = std::env::temp_dir().join(format!("windtrain-discon-latin1-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("DISCON.IN");
    let mut bytes = NREL5MW_DISCON.as_bytes().to_vec();
    bytes.extend_from_slice(b"! 12 \xb0C\n");
    std::fs::write(&p, &bytes).unwrap();
    let d = Discon::read(&p).unwrap();
    let a = RoscoParams::from_discon(&d).unwrap();
    let b = RoscoParams::from_discon(&Discon::nrel5mw().unwrap()).unwrap();
    assert_eq!(a, b);
}

/// The controller on files at the edges of what validates (each pair equal, constant power far
/// above rated where `VS_RtPwr / w` falls below `VS_MinTq`, both torque modes, pitch saturation
/// on and off), stepped over generator speeds from 0 to 5 x rated and winds from 0 to 40 m/s:
/// never a panic, commands finite and inside the file's hardware limits.
#[test]
fn the_controller_never_panics_on_boundary_files() {
    let max_pit = "1.57";
    let all_max = vec![max_pit; 60].join(" ");
    let files: Vec<Vec<(&str, &str)>> = vec![
        vec![],
        vec![("VS_MinOMSpd", "122.90967")],
        vec![("VS_MinTq", "4.74029e+04")],
        vec![
            ("VS_MinTq", "4.74029e+04"),
            ("VS_ConstPower", "0"),
            ("VS_RtTq", "4.74029e+04"),
        ],
        vec![("PS_BldPitchMin", &all_max)],
        vec![("PC_FinePit", max_pit), ("PS_Mode", "0")],
        vec![
            ("PC_MinPit", "0.0"),
            ("PC_FinePit", "0.0"),
            ("VS_MinTq", "2000"),
        ],
        vec![
            ("VS_ControlMode", "1"),
            ("VS_MinTq", "2773.29"),
            ("VS_MinOMSpd", "34.645"),
            ("VS_Rgn2K", "2.31055"),
        ],
        vec![("VS_ControlMode", "1"), ("VS_ArSatTq", "34904.99")],
        vec![
            ("VS_ControlMode", "1"),
            ("VS_MinOMSpd", "0"),
            ("VS_MinTq", "0"),
        ],
        vec![("SS_Mode", "0"), ("PC_ControlMode", "0")],
    ];
    let mut stepped = 0;
    for edits in files {
        let d = Discon::parse(&edit(&edits), "edge.IN").unwrap();
        let p = match RoscoParams::from_discon(&d) {
            Ok(p) => p,
            Err(e) => panic!("{edits:?} should validate: {e}"),
        };
        let (lo_tq, hi_tq) = (p.vs_min_tq_n_m, p.vs_max_tq_n_m.max(p.vs_min_tq_n_m));
        let (lo_pit, hi_pit) = (p.pc_min_pit_rad, p.pc_max_pit_rad);
        for k in 0..=10 {
            let speed = p.vs_ref_spd_rad_s * 0.5 * k as f64;
            for wind in [0.0, 3.0, 11.4, 25.0, 40.0] {
                let mut c = RoscoController::new(p.clone(), speed, 0.0, 0.0, wind);
                for j in 0..200 {
                    // the speed wanders through the range so every region and its PI are met
                    let w = speed * (1.0 + 0.5 * (j as f64 * 0.05).sin());
                    let (tq, pit) = c.step(w, wind, 0.0125);
                    assert!(
                        tq.is_finite() && pit.is_finite(),
                        "{edits:?}: torque {tq}, pitch {pit}"
                    );
                    // the rate limiter starts from the initial torque 0; after that the limits hold
                    assert!(
                        pit >= lo_pit - 1e-12 && pit <= hi_pit + 1e-12,
                        "{edits:?}: pitch {pit} outside [{lo_pit}, {hi_pit}]"
                    );
                    assert!(tq <= hi_tq + 1e-9, "{edits:?}: torque {tq} above {hi_tq}");
                    if j > 0 && lo_tq <= 0.0 {
                        assert!(tq >= lo_tq - 1e-9, "{edits:?}: torque {tq} below {lo_tq}");
                    }
                    stepped += 1;
                }
            }
        }
    }
    assert_eq!(stepped, 11 * 11 * 5 * 200);
}
