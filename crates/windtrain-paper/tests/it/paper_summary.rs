//! `windtrain paper`'s summary.json keeps its stable keys, and failed cases reach the summary and
//! the report as failures (null, "failed", counted in the verdicts), never as numbers.
//!
//! The key list below was read from the summary.json written by the code before paper.rs was
//! split into paper/ (commit bde026a): it is the format that downstream scripts rely on.

use std::collections::BTreeSet;
use std::sync::OnceLock;

use serde_json::Value;
use windtrain_core::Progress;
use windtrain_paper::run_paper;
use windtrain_paper::{PaperResults, paper_sections, paper_summary};
use windtrain_report::Agreement;
use windtrain_study::Scenario;

/// Every key path of summary.json except the per-grid, per-table and per-factor families, which
/// [`golden_keys`] adds. `a[]` is an array of objects (or of arrays) named `a`.
const KEYS: &[&str] = &[
    "contribution_rates.definitions.integrated",
    "contribution_rates.definitions.paper",
    "contribution_rates.definitions.robust",
    "contribution_rates.units",
    "contribution_rates.window_start_s",
    "mesh_forces.channels[].name",
    "mesh_forces.channels[].steady_mean",
    "mesh_forces.channels[].steady_std",
    "mesh_forces.channels[].turbulent_mean",
    "mesh_forces.channels[].turbulent_std",
    "mesh_forces.channels[].unit",
    "mesh_forces.units",
    "mesh_forces.window_start_s",
    "scenario",
    "seeds.k_gamma",
    "seeds.mean_std_rp_left",
    "seeds.mean_std_rp_right",
    "seeds.mean_std_sp_left",
    "seeds.mean_std_sp_right",
    "seeds.seeds",
    "seeds.seeds_above_k_gamma",
    "seeds.sl_rp_left",
    "seeds.sl_rp_right",
    "seeds.sl_sp_left",
    "seeds.sl_sp_right",
    "seeds.units",
    "timing_s.effect_runs",
    "timing_s.seeds",
    "timing_s.stiffness_sweeps",
    "timing_s.tables",
    "timing_s.threads",
    "timing_s.torque_revolution",
    "timing_s.total",
    "timing_s.wind_bins",
    "torque_revolution.cases[].blade_1p_amplitude_n_m",
    "torque_revolution.cases[].blade_min_azimuth_deg",
    "torque_revolution.cases[].hub_3p_amplitude_n_m",
    "torque_revolution.cases[].hub_mean_n_m",
    "torque_revolution.cases[].hub_range_n_m",
    "torque_revolution.cases[].label",
    "torque_revolution.rotor_speed_rpm",
    "torque_revolution.start_time_s",
    "torque_revolution.units.azimuth",
    "torque_revolution.units.torque",
    "wind_bins.k_gamma",
    "wind_bins.rows[].above_k_gamma",
    "wind_bins.rows[].error",
    "wind_bins.rows[].mean_hub_torque_n_m",
    "wind_bins.rows[].sl",
    "wind_bins.rows[].speed_m_s",
    "wind_bins.units.mean_hub_torque_n_m",
    "wind_bins.units.sl",
    "wind_bins.units.speed_m_s",
    "windtrain_version",
];

/// Keys added for issue 20 (whole-planet SL, K_gamma, helix split, the tie table, the
/// controller, the SL > N flag); the keys above stay.
const KEYS_ISSUE20: &[&str] = &[
    "planet_count",
    // Which gear integrator the cases ran and why (auto is the default).
    "gear_integrator.ran",
    "gear_integrator.reason",
    "herringbone_tie.conditions",
    "herringbone_tie.integrator",
    "herringbone_tie.statement",
    "herringbone_tie.reading",
    "herringbone_tie.rows[].tie_n_per_m",
    "herringbone_tie.rows[].sl_rp_left",
    "herringbone_tie.rows[].sl_rp_right",
    "herringbone_tie.rows[].sl_sp_left",
    "herringbone_tie.rows[].sl_sp_right",
    "herringbone_tie.rows[].tensile_output_samples",
    "herringbone_tie.rows[].sl_above_planet_count",
    "herringbone_tie.rows[].error",
    "herringbone_tie.units.tie_n_per_m",
    "herringbone_tie.units.sl",
    "seeds.k_gamma_per_seed",
    "seeds.whole_planet_sl_rp",
    "seeds.whole_planet_sl_sp",
    "seeds.helix_left_share_rp[]",
    "seeds.helix_left_share_sp[]",
    "seeds.seeds_half_sl_above_k_gamma",
    "seeds.tensile_output_samples",
    "seeds.sl_above_planet_count",
    "seeds.design_check",
    "timing_s.herringbone_tie",
    "wind_bins.control_mode",
    "wind_bins.rows[].half_sl_above_k_gamma",
    "wind_bins.rows[].mean_pitch_deg",
    "wind_bins.rows[].max_pitch_deg",
    "wind_bins.rows[].tensile_output_samples",
    "wind_bins.rows[].sl_above_planet_count",
];

/// The whole-planet keys of one case (a table row, a bin, a tie row).
const WHOLE_KEYS: &[&str] = &[
    "whole_planet_sl_rp",
    "whole_planet_sl_sp",
    "k_gamma_whole_planet",
    "helix_left_share_rp",
    "helix_left_share_sp",
];

/// The keys of `whole_units()` under a prefix.
const WHOLE_UNIT_KEYS: &[&str] = &[
    "whole_planet_sl",
    "k_gamma_whole_planet",
    "helix_left_share",
    "tensile_output_samples",
    "sl_above_planet_count",
];

const GRID_KEYS: &[&str] = &[
    "case_duration_s",
    "case_transient_s",
    "failed_cases",
    "layout",
    "sl_rp_left[]",
    "sl_rp_right[]",
    "sl_sp_left[]",
    "sl_sp_right[]",
    "units.sl",
    "units.stiffness",
    "k_gamma_whole_planet[]",
    "whole_planet_sl_rp[]",
    "whole_planet_sl_sp[]",
    "x_n_per_m",
    "x_parameter",
    "y_n_per_m",
    "y_parameter",
];

const TABLE_KEYS: &[&str] = &[
    "effects",
    "parameter",
    "rows[].amplitude_rp_left",
    "rows[].amplitude_sp_left",
    "rows[].error",
    "rows[].mean_hub_torque_n_m",
    "rows[].peak_to_peak_rp_left",
    "rows[].peak_to_peak_sp_left",
    "rows[].sl_rp_left",
    "rows[].sl_rp_right",
    "rows[].sl_sp_left",
    "rows[].sl_sp_right",
    "rows[].value",
    "units.amplitude",
    "units.mean_hub_torque_n_m",
    "units.sl",
    "units.value",
    "rows[].tensile_output_samples",
    "rows[].sl_above_planet_count",
    "rows[].paper_sl_rp_left",
    "rows[].paper_sl_sp_left",
    "rows[].vs_paper_rp_left_pct",
    "rows[].vs_paper_rp_left_amplitude_pct",
];

const SIGNALS: [&str; 4] = ["sl_rp1_L", "sl_rp1_R", "sl_sp1_L", "sl_sp1_R"];

fn golden_keys() -> BTreeSet<String> {
    let mut k: BTreeSet<String> = KEYS.iter().map(|s| s.to_string()).collect();
    k.extend(KEYS_ISSUE20.iter().map(|s| s.to_string()));
    for w in WHOLE_KEYS {
        k.insert(format!("wind_bins.rows[].{w}"));
        k.insert(format!("herringbone_tie.rows[].{w}"));
        k.insert(format!("table3.rows[].{w}"));
        k.insert(format!("table4.rows[].{w}"));
    }
    for u in WHOLE_UNIT_KEYS {
        k.insert(format!("seeds.whole_planet_units.{u}"));
        k.insert(format!("herringbone_tie.units.whole_planet.{u}"));
        k.insert(format!("table3.whole_planet_units.{u}"));
        k.insert(format!("table4.whole_planet_units.{u}"));
    }
    for grid in ["ks_kp", "kr_kp"] {
        k.extend(
            GRID_KEYS
                .iter()
                .map(|g| format!("stiffness_sweeps.{grid}.{g}")),
        );
    }
    for table in ["table3", "table4"] {
        k.extend(TABLE_KEYS.iter().map(|t| format!("{table}.{t}")));
    }
    for signal in SIGNALS {
        for factor in ["turbulence", "tower_shadow", "wind_shear"] {
            for stat in [
                "integrated_pct",
                "paper_max_pct",
                "paper_mean_pct",
                "paper_min_pct",
                "robust_max_pct",
                "robust_mean_pct",
                "robust_min_pct",
            ] {
                k.insert(format!("contribution_rates.{factor}.{signal}.{stat}"));
            }
        }
        k.insert(format!(
            "contribution_rates.rate_of_change_mean_abs_pct.{signal}"
        ));
        k.insert(format!(
            "contribution_rates.undefined_samples_paper_definition.{signal}"
        ));
    }
    k
}

/// The key paths of `v`: objects recurse, an array of objects or arrays recurses as `name[]`,
/// anything else (and the scenario, whose format is the scenario file's) is a leaf.
fn key_paths(v: &Value, path: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) if path != "scenario" => {
            for (k, x) in m {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                key_paths(x, &p, out);
            }
        }
        Value::Array(a) if matches!(a.first(), Some(Value::Object(_) | Value::Array(_))) => {
            for x in a {
                key_paths(x, &format!("{path}[]"), out);
            }
        }
        _ => {
            out.insert(path.to_string());
        }
    }
}

/// Every analysis on very short runs: 2 x 2 grids, two values per table, one seed, two bins.
fn results() -> &'static PaperResults {
    static R: OnceLock<PaperResults> = OnceLock::new();
    R.get_or_init(|| {
        let mut s = Scenario::default();
        s.simulation.duration_s = 1.0;
        s.simulation.transient_s = 0.3;
        let p = &mut s.study.paper;
        p.case_duration_s = 0.8;
        p.case_transient_s = 0.3;
        p.grid_points = 2;
        p.shear_exponents = vec![0.0, 0.2];
        p.tower_top_radii_m = vec![0.6, 1.0];
        p.seeds = 1;
        p.wind_bins_m_s = vec![8.0, 15.0];
        run_paper(&s, &[], None, false, &Progress::new())
            .unwrap_or_else(|e| panic!("the short paper run failed: {e}"))
    })
}

#[test]
fn summary_keeps_every_stable_key() {
    let r = results();
    let mut got = BTreeSet::new();
    key_paths(&paper_summary(r), "", &mut got);
    let want = golden_keys();
    let missing: Vec<_> = want.difference(&got).collect();
    let extra: Vec<_> = got.difference(&want).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "missing {missing:?}, extra {extra:?}"
    );
}

#[test]
fn summary_values_are_the_results() {
    let r = results();
    let s = paper_summary(r);
    let t3 = r.table3.as_ref().unwrap();
    for (row, js) in t3.rows.iter().zip(s["table3"]["rows"].as_array().unwrap()) {
        let sl = row.sl.unwrap();
        assert_eq!(js["value"], row.value);
        assert_eq!(js["sl_rp_left"], sl.rp_left);
        assert_eq!(js["sl_sp_right"], sl.sp_right);
        // The paper's "amplitude" is SL - 1 (docs/model.md row 24).
        assert_eq!(js["amplitude_sp_left"], sl.sp_left - 1.0);
    }
    assert_eq!(s["table3"]["effects"], t3.effects);
    assert_eq!(s["table3"]["parameter"], "wind.shear_exponent");
    assert_eq!(s["table4"]["parameter"], "wind.tower_top_radius_m");
    let g = r.grid_sun.as_ref().unwrap();
    assert_eq!(
        s["stiffness_sweeps"]["ks_kp"]["sl_rp_left"],
        serde_json::json!(g.sl_rp_left)
    );
    assert_eq!(
        s["stiffness_sweeps"]["ks_kp"]["layout"],
        "[y index][x index]"
    );
    let bins = s["wind_bins"]["rows"].as_array().unwrap();
    assert_eq!(bins.len(), 2);
    for b in bins {
        assert!(b["error"].is_null(), "{b}");
        assert_eq!(b["sl"].as_array().map(Vec::len), Some(4), "{b}");
    }
    assert_eq!(s["timing_s"], serde_json::json!(r.timing_s));
}

#[test]
fn failed_cases_are_null_in_the_summary_and_skipped_by_the_verdicts() {
    let mut r = results().clone();
    let g = r.grid_sun.as_mut().unwrap();
    // One failed corner, as the analyses now mark it (NaN in every map).
    for z in [
        &mut g.sl_rp_left,
        &mut g.sl_rp_right,
        &mut g.sl_sp_left,
        &mut g.sl_sp_right,
    ] {
        z[1][1] = f64::NAN;
    }
    g.failed = vec!["case-0003: unstable".into()];
    let t3 = r.table3.as_mut().unwrap();
    t3.rows[1].sl = None;
    t3.rows[1].peak_to_peak = None;
    t3.rows[1].error = Some("unstable".into());

    // The only seed failed: no seed passed the design check.
    r.seeds.as_mut().unwrap().sl_rp_left[0] = f64::NAN;

    let s = paper_summary(&r);
    assert!(s["stiffness_sweeps"]["ks_kp"]["sl_rp_left"][1][1].is_null());
    assert_eq!(
        s["stiffness_sweeps"]["ks_kp"]["failed_cases"][0],
        "case-0003: unstable"
    );
    let row = &s["table3"]["rows"][1];
    assert!(row["sl_rp_left"].is_null() && row["amplitude_rp_left"].is_null());
    assert_eq!(row["error"], "unstable");

    let sections = paper_sections(&r);
    let grid = sections.iter().find(|x| x.id == "fig12-13").unwrap();
    assert!(grid.setup.contains("1 case(s) failed"), "{}", grid.setup);
    for v in &grid.verdicts {
        assert!(v.evidence.contains("1 failed case(s) left out"), "{v:?}");
    }
    // Section 3.1.1 compares both grids; it counts the sun grid's failure.
    let ring = sections.iter().find(|x| x.id == "fig14-15").unwrap();
    assert!(
        ring.verdicts
            .last()
            .unwrap()
            .evidence
            .contains("1 failed case(s) left out")
    );
    // A two-row table with one failed row cannot show a trend.
    let table = sections.iter().find(|x| x.id == "table3").unwrap();
    for v in &table.verdicts {
        assert_eq!(v.agreement, Agreement::Undecided, "{v:?}");
        assert!(v.evidence.contains("1 failed case(s) left out"), "{v:?}");
    }
    assert!(table.tables[0].rows[1].contains(&"failed".to_string()));
    let beyond = sections.iter().find(|x| x.id == "beyond").unwrap();
    let check = &beyond.verdicts[0];
    assert_eq!(check.agreement, Agreement::Undecided, "{check:?}");
    assert!(check.evidence.contains("of 0 seeds") && check.evidence.contains("1 failed case(s)"));
}

#[test]
fn every_seed_bin_and_row_has_whole_planet_sl_and_k_gamma() {
    let r = results();
    let s = paper_summary(r);
    let check = |o: &Value, what: &str, per_half_max: f64| {
        let rp = o["whole_planet_sl_rp"].as_f64();
        let sp = o["whole_planet_sl_sp"].as_f64();
        let k = o["k_gamma_whole_planet"].as_f64();
        let (Some(rp), Some(sp), Some(k)) = (rp, sp, k) else {
            panic!("{what}: no whole-planet SL or K_gamma in {o}");
        };
        // K_gamma is the larger whole-planet SL; a maximum over planets of a ratio whose mean is 1
        // is at least 1; and the whole-planet sl_i = N (F^L + F^R) / sum (F^L + F^R) is a
        // weighted mean of the two per-half sl_i, so it never exceeds the larger per-half SL.
        assert_eq!(k, rp.max(sp), "{what}");
        assert!(k >= 1.0 - 1e-12, "{what}: {k}");
        assert!(k <= per_half_max + 1e-12, "{what}: {k} > {per_half_max}");
    };
    let max4 = |v: &[Value]| v.iter().filter_map(Value::as_f64).fold(f64::MIN, f64::max);
    for b in s["wind_bins"]["rows"].as_array().unwrap() {
        check(b, "bin", max4(b["sl"].as_array().unwrap()));
        assert_eq!(b["sl_above_planet_count"], false, "{b}");
    }
    for t in ["table3", "table4"] {
        for row in s[t]["rows"].as_array().unwrap() {
            let m = ["sl_rp_left", "sl_rp_right", "sl_sp_left", "sl_sp_right"]
                .iter()
                .filter_map(|k| row[*k].as_f64())
                .fold(f64::MIN, f64::max);
            check(row, t, m);
        }
    }
    let seeds = &s["seeds"];
    let n = seeds["seeds"].as_array().unwrap().len();
    for i in 0..n {
        let o = serde_json::json!({
            "whole_planet_sl_rp": seeds["whole_planet_sl_rp"][i],
            "whole_planet_sl_sp": seeds["whole_planet_sl_sp"][i],
            "k_gamma_whole_planet": seeds["k_gamma_per_seed"][i],
        });
        let m = ["sl_rp_left", "sl_rp_right", "sl_sp_left", "sl_sp_right"]
            .iter()
            .filter_map(|k| seeds[*k][i].as_f64())
            .fold(f64::MIN, f64::max);
        check(&o, "seed", m);
    }
    // The report shows them: every table of these analyses has a K_gamma column.
    for id in ["table3", "table4", "beyond", "herringbone-tie"] {
        let sec = paper_sections(r).into_iter().find(|x| x.id == id).unwrap();
        assert!(
            sec.tables
                .iter()
                .any(|t| t.header.iter().any(|h| h == "K_gamma")),
            "{id}"
        );
    }
}

#[test]
fn the_design_check_compares_k_gamma_not_the_per_half_sl() {
    // A gearbox whose planets share evenly (K_gamma 1.002) but whose helices split 61/39 (per-half
    // SL 1.25): it passes the IEC check, and the per-half SL gets its own line.
    let mut r = results().clone();
    let sd = r.seeds.as_mut().unwrap();
    sd.sl_rp_left[0] = 1.25;
    sd.k_gamma_per_seed[0] = 1.002;
    sd.seeds_half_sl_above_k_gamma = 1;
    sd.seeds_above_k_gamma = 0;
    let sections = paper_sections(&r);
    let beyond = sections.iter().find(|x| x.id == "beyond").unwrap();
    let check = &beyond.verdicts[0];
    assert_eq!(check.agreement, Agreement::Reproduced, "{check:?}");
    assert!(check.claim.contains("K_gamma"), "{check:?}");
    assert!(check.evidence.contains("0 of 1 seeds"), "{check:?}");
    assert!(
        beyond
            .setup
            .contains("1 of 1 seeds have a per-half SL above"),
        "{}",
        beyond.setup
    );
    // And the other way: K_gamma above the design value fails it whatever the per-half SL.
    let sd = r.seeds.as_mut().unwrap();
    sd.sl_rp_left[0] = 1.05;
    sd.k_gamma_per_seed[0] = 1.15;
    let sections = paper_sections(&r);
    let beyond = sections.iter().find(|x| x.id == "beyond").unwrap();
    assert_eq!(beyond.verdicts[0].agreement, Agreement::NotReproduced);
}

#[test]
fn an_sl_above_the_planet_count_is_never_printed_as_a_result() {
    // The calibrated 4.5 m/s bin printed SL_rp^L 18.52 for three planets: impossible for pushing
    // meshes (sl_i <= N), so the table flags it and the summary marks it.
    let mut r = results().clone();
    let b = &mut r.wind_bins.as_mut().unwrap().rows[0];
    b.sl.as_mut().unwrap().rp_left = 18.52;
    let s = paper_summary(&r);
    assert_eq!(s["wind_bins"]["rows"][0]["sl_above_planet_count"], true);
    let sections = paper_sections(&r);
    let beyond = sections.iter().find(|x| x.id == "beyond").unwrap();
    let bins = beyond.tables.last().unwrap();
    assert!(
        bins.rows[0]
            .iter()
            .any(|c| c == "18.5200 impossible (> N = 3)"),
        "{:?}",
        bins.rows[0]
    );
    // A run with pulling contacts is invalid whatever its SL.
    let b = &mut r.wind_bins.as_mut().unwrap().rows[1];
    b.tensile_output_samples = Some(7);
    let sections = paper_sections(&r);
    let beyond = sections.iter().find(|x| x.id == "beyond").unwrap();
    let bins = beyond.tables.last().unwrap();
    assert!(
        bins.rows[1]
            .iter()
            .any(|c| c == "invalid (7 tensile samples)")
    );
}
