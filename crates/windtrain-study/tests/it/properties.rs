//! Property-based tests over the configuration space: the whole scenario (every section:
//! simulation, wind, turbine, aero, gearbox, gear_solver, study.paper) and each stage's own
//! configuration (`WindConfig`, `TurbineConfig`, `AeroRunConfig`, `GearboxConfig`,
//! `GearSimConfig`, with the keys a scenario sets elsewhere), field by field, through the same
//! `--set` path as the command line and the same validation as a file.
//!
//! Properties (issue 12):
//! - a scenario that validates runs a short case (4 x 4 grid, about a second) without panic, and
//!   every number it returns is finite; a wind configuration that validates generates a small
//!   field of finite velocities; a gearbox that validates has a finite static solution and modes
//!   (or a refusal that says the spectrum is ill-conditioned);
//! - a scenario that does not validate gets an error that names one of the fields that were
//!   changed by its dotted path (`wind.grid_ny`), and an out-of-range error quotes the value.
//!
//! Values are drawn inside and outside the documented ranges: near the default, its negative,
//! 0, NaN, +-inf, huge (1e300), tiny (1e-300) and log-uniform magnitudes. The seed is fixed
//! (`PROPTEST_RNG_SEED` overrides it) and the case counts keep the CI run near 4 s on two cores;
//! a longer local run (about a minute per 1500 cases):
//! `PROPTEST_CASES=1500 PROPTEST_RNG_SEED=3 cargo test -p windtrain-study --test properties`.
//! The regression tests at the end pin the validation holes these properties found.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use serde_json::Value;
use windtrain_core::{ConfigError, ErrorKind, HasKind, Progress, Validate};
use windtrain_study::Scenario;

/// The short case every generated scenario starts from (cheap: a 4 x 4 grid over 1 s).
const BASE: &[&str] = &[
    "simulation.duration_s=1.0",
    "simulation.transient_s=0.2",
    "simulation.output_rate_hz=100",
    "wind.grid_ny=4",
    "wind.grid_nz=4",
    "wind.dt_s=0.1",
    "aero.dt_s=0.02",
];

/// Fields that are unset (absent from the default tree) but may be given.
const OPTIONAL: &[(&str, f64)] = &[
    ("turbine.rotor_speed_rpm", 11.0),
    ("gear_solver.step_s", 5e-5),
    ("turbine.drivetrain.gearbox_ratio", 100.0),
];

/// One leaf that can be changed: its dotted path, the base value, and whether it is an integer.
#[derive(Debug, Clone)]
enum Leaf {
    Float(String, f64),
    Int(String, u64),
    Bool(String, bool),
}

/// Every numeric and boolean leaf of `tree` below `prefix` (arrays are left out: `--set` sets a
/// whole array, which is a separate case).
fn leaves(tree: &Value, prefix: &str, out: &mut Vec<Leaf>) {
    if let Value::Object(m) = tree {
        for (k, v) in m {
            let p = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                Value::Object(_) => leaves(v, &p, out),
                Value::Number(n) if n.is_u64() => out.push(Leaf::Int(p, n.as_u64().unwrap_or(0))),
                Value::Number(n) => out.push(Leaf::Float(p, n.as_f64().unwrap_or(0.0))),
                Value::Bool(b) => out.push(Leaf::Bool(p, *b)),
                _ => {}
            }
        }
    }
}

/// The value tree of `T` loaded with `base` overrides (the starting point of the changes).
fn base_tree<T>(base: &[&str]) -> Value
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default + Validate,
{
    let s: T = windtrain_core::load(
        None,
        &base.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
    )
    .expect("the base case validates");
    // the scenario serialises its sections without the keys it owns elsewhere
    serde_json::to_value(&s).expect("serialisable")
}

/// All leaves of `T` (loaded with `base`) that a user may set, plus `optional` unset ones.
fn all_leaves<T>(base: &[&str], optional: &[(&str, f64)]) -> Vec<Leaf>
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default + Validate,
{
    let mut v = Vec::new();
    leaves(&base_tree::<T>(base), "", &mut v);
    for (p, x) in optional {
        v.push(Leaf::Float(p.to_string(), *x));
    }
    v
}

/// A float drawn inside and outside the range around `base`.
fn float_value(base: f64) -> BoxedStrategy<f64> {
    let b = if base == 0.0 { 1.0 } else { base };
    prop_oneof![
        4 => (-1.0f64..1.0).prop_map(move |e| b * 10f64.powf(e)),
        1 => Just(-b),
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(1e-300),
        2 => (-12.0f64..12.0, any::<bool>())
            .prop_map(|(e, neg)| if neg { -(10f64.powf(e)) } else { 10f64.powf(e) }),
    ]
    .boxed()
}

/// An integer drawn inside and outside the range around `base`, as override text.
fn int_value(base: u64) -> BoxedStrategy<String> {
    prop_oneof![
        4 => (0u64..=2 * base.max(1) + 2).prop_map(|i| i.to_string()),
        1 => Just("0".to_string()),
        1 => Just("1".to_string()),
        1 => Just("-1".to_string()),
        1 => Just("1000000000".to_string()),
        1 => Just(u64::MAX.to_string()),
        1 => Just("2.5".to_string()),
    ]
    .boxed()
}

/// TOML text of a float for a `--set` override.
fn float_text(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:e}")
    }
}

/// One change: path and override text, and the float it stands for (to check the quoted value).
#[derive(Debug, Clone)]
struct Change {
    path: String,
    text: String,
    float: Option<f64>,
}

fn change(leaf: Leaf) -> BoxedStrategy<Change> {
    match leaf {
        Leaf::Float(p, b) => float_value(b)
            .prop_map(move |x| Change {
                path: p.clone(),
                text: float_text(x),
                float: Some(x),
            })
            .boxed(),
        Leaf::Int(p, b) => int_value(b)
            .prop_map(move |t| Change {
                path: p.clone(),
                text: t,
                float: None,
            })
            .boxed(),
        Leaf::Bool(p, b) => Just(Change {
            path: p.clone(),
            text: (!b).to_string(),
            float: None,
        })
        .boxed(),
    }
}

/// One to three changes of distinct random fields.
fn changes(all: Vec<Leaf>) -> BoxedStrategy<Vec<Change>> {
    proptest::sample::subsequence(all, 1..=3)
        .prop_flat_map(|ls| ls.into_iter().map(change).collect::<Vec<_>>())
        .boxed()
}

/// Whether `e` names one of the changed fields (and, when out of range, quotes its value).
fn names_a_changed_field(e: &ConfigError, ch: &[Change]) -> Result<(), String> {
    let msg = e.to_string();
    let named = |f: &str| ch.iter().find(|c| c.path == f);
    match e {
        ConfigError::OutOfRange { field, value, .. } => {
            let Some(c) = named(field) else {
                return Err(format!("names `{field}`, not a changed field: {msg}"));
            };
            if let Some(x) = c.float {
                let v: f64 = value
                    .parse()
                    .map_err(|_| format!("value `{value}` is not a number: {msg}"))?;
                if !(v == x || (v.is_nan() && x.is_nan())) {
                    return Err(format!("quotes {value}, the value set was {x}: {msg}"));
                }
            }
            Ok(())
        }
        ConfigError::Inconsistent { fields, .. } => {
            if fields.split(", ").any(|f| named(f).is_some()) {
                Ok(())
            } else {
                Err(format!("names {fields}, none of them changed: {msg}"))
            }
        }
        ConfigError::Parse { .. } => {
            if ch.iter().any(|c| msg.contains(&c.path)) {
                Ok(())
            } else {
                Err(format!("parse error names no changed field: {msg}"))
            }
        }
        other => Err(format!("unexpected error kind: {other}")),
    }
}

/// Every number of a run is finite.
fn finite_run(r: &windtrain_study::RunResult) -> Result<(), String> {
    let all = |name: &str, v: &[f64]| -> Result<(), String> {
        match v.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(format!("{name}[{i}] = {}", v[i])),
            None => Ok(()),
        }
    };
    all("aero.hub_torque_n_m", &r.aero.hub_torque_n_m)?;
    all("aero.thrust_n", &r.aero.thrust_n)?;
    all("aero.power_w", &r.aero.power_w)?;
    for (i, p) in r.gear.sun_planet_force_n.left.iter().enumerate() {
        all(&format!("gear.sun_planet_force_n.left[{i}]"), p)?;
    }
    for (i, p) in r.gear.ring_planet_force_n.right.iter().enumerate() {
        all(&format!("gear.ring_planet_force_n.right[{i}]"), p)?;
    }
    let ls = &r.load_sharing;
    all(
        "load_sharing",
        &[
            ls.sp_left.global_sl,
            ls.sp_right.global_sl,
            ls.rp_left.global_sl,
            ls.rp_right.global_sl,
        ],
    )
}

/// Rough cost of a run in units of work (grid points x wind steps + rotor steps + gear steps): the
/// property test runs only short cases, and a valid but long scenario is checked for validation
/// only.
fn cheap(s: &Scenario) -> bool {
    let Ok(st) = s.stage_configs() else {
        return false;
    };
    let pts = (st.wind.grid_ny * st.wind.grid_nz) as f64;
    let wind = pts * st.wind.n_steps() as f64;
    let aero = st.aero.duration_s / st.aero.dt_s;
    // The RK4 step is bounded below by the stability limit: refuse to estimate stiff cases.
    let gear = match windtrain_gear::GearModel::new(&st.gearbox)
        .and_then(|m| windtrain_gear::stability_limit(&m))
    {
        Ok(l) => st.gear_solver.duration_s / (l.limit_s * st.gear_solver.step_margin),
        Err(_) => return true, // the run itself reports the error
    };
    let gear = match st.gear_solver.step_s {
        Some(h) => st.gear_solver.duration_s / h,
        None => gear,
    };
    wind < 2e5 && aero < 2e4 && gear < 1e5 && st.wind.grid_ny * st.wind.grid_nz <= 64
}

/// The CI configuration: a fixed seed and few cases; `PROPTEST_CASES` / `PROPTEST_RNG_SEED`
/// override them for a longer local run.
fn runner(cases: u32) -> TestRunner {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(cases);
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(12);
    let config = Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    };
    TestRunner::new(config)
}

fn load_as<T>(base: &[&str], ch: &[Change]) -> Result<T, ConfigError>
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default + Validate,
{
    let mut sets: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    sets.extend(ch.iter().map(|c| format!("{}={}", c.path, c.text)));
    windtrain_core::load::<T>(None, &sets)
}

fn load(ch: &[Change]) -> Result<Scenario, ConfigError> {
    load_as::<Scenario>(BASE, ch)
}

fn scenario_changes() -> BoxedStrategy<Vec<Change>> {
    changes(all_leaves::<Scenario>(BASE, OPTIONAL))
}

/// Every refusal of a `T` loaded from `base` plus random changes names a changed field.
fn refusals_name_fields<T>(base: &[&str], optional: &[(&str, f64)], cases: u32)
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default + Validate,
{
    let mut r = runner(cases);
    r.run(&changes(all_leaves::<T>(base, optional)), |ch| {
        if let Err(e) = load_as::<T>(base, &ch) {
            names_a_changed_field(&e, &ch).map_err(TestCaseError::fail)?;
        }
        Ok(())
    })
    .unwrap();
}

/// Validation only, many cases (cheap): every refusal names a changed field.
#[test]
fn every_refusal_names_a_changed_field() {
    let mut r = runner(1000);
    r.run(&scenario_changes(), |ch| {
        if let Err(e) = load(&ch) {
            names_a_changed_field(&e, &ch).map_err(TestCaseError::fail)?;
        }
        Ok(())
    })
    .unwrap();
}

/// Valid scenarios run: few cases (each a short pipeline run).
#[test]
fn every_valid_short_scenario_runs_with_finite_results() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let (cases, ran) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let mut r = runner(96);
    r.run(&scenario_changes(), |ch| {
        cases.fetch_add(1, Ordering::Relaxed);
        let Ok(s) = load(&ch) else {
            return Ok(());
        };
        if !cheap(&s) {
            return Ok(());
        }
        ran.fetch_add(1, Ordering::Relaxed);
        match windtrain_study::run_scenario(&s, &Progress::new()) {
            Ok(res) => finite_run(&res).map_err(|e| TestCaseError::fail(format!("{ch:?}: {e}")))?,
            // A resource limit known only at run time (memory) may still refuse a valid
            // scenario, as bad input naming a changed field; anything else is a hole.
            Err(e)
                if e.kind() == ErrorKind::Input
                    && ch.iter().any(|c| {
                        e.to_string()
                            .contains(c.path.rsplit('.').next().unwrap_or(&c.path))
                    }) => {}
            Err(e) => {
                return Err(TestCaseError::fail(format!(
                    "a scenario that validates failed to run: {e} ({ch:?})"
                )));
            }
        }
        Ok(())
    })
    .unwrap();
    let (cases, ran) = (cases.into_inner(), ran.into_inner());
    eprintln!("{ran} of {cases} generated scenarios validated and ran");
    // Not vacuous: a fifth to a third of the one-to-three-field changes stay valid and short
    // (19 to 44 of 96 and of 150 seen); fewer than an eighth would mean the generator drifted.
    assert!(8 * ran >= cases, "only {ran} of {cases} ran");
}

/// The stage configurations alone, with the keys the scenario sets from elsewhere (wind duration,
/// seed, hub height and overhang; the carrier speed; the gear run's duration and rates).
#[test]
fn stage_config_refusals_name_a_changed_field() {
    refusals_name_fields::<windtrain_wind::WindConfig>(
        &["grid_ny=4", "grid_nz=4", "duration_s=2", "dt_s=0.1"],
        &[],
        300,
    );
    refusals_name_fields::<windtrain_gear::GearboxConfig>(&[], &[], 300);
    refusals_name_fields::<windtrain_gear::GearSimConfig>(&[], &[("step_s", 1e-5)], 200);
    refusals_name_fields::<windtrain_aero::TurbineConfig>(&[], &[("rotor_speed_rpm", 11.0)], 200);
    refusals_name_fields::<windtrain_aero::AeroRunConfig>(&[], &[], 200);
}

/// A wind configuration that validates generates a small field with finite velocities; a
/// gearbox that validates has a finite static solution and modes or a clear numerical refusal.
#[test]
fn valid_wind_and_gearbox_configs_compute_finite_results() {
    let base = ["grid_ny=4", "grid_nz=4", "duration_s=2", "dt_s=0.1"];
    let mut r = runner(48);
    r.run(
        &changes(all_leaves::<windtrain_wind::WindConfig>(&base, &[])),
        |ch| {
            let Ok(c) = load_as::<windtrain_wind::WindConfig>(&base, &ch) else {
                return Ok(());
            };
            if c.grid_ny * c.grid_nz > 64 || c.n_steps() > 2000 || c.tower_points > 8 {
                return Ok(());
            }
            match windtrain_wind::generate(&c, &Progress::new()) {
                Ok(f) => {
                    let (totals, _) = f.node_totals(true);
                    let bad = f
                        .fluctuations()
                        .iter()
                        .chain(f.extra_fluctuations())
                        .chain(&totals)
                        .any(|x| !x.is_finite());
                    prop_assert!(!bad, "non-finite velocity for {ch:?}");
                }
                Err(e) => prop_assert!(
                    e.kind() == ErrorKind::Input
                        && ch.iter().any(|c| e.to_string().contains(c.path.as_str())),
                    "{e} ({ch:?})"
                ),
            }
            Ok(())
        },
    )
    .unwrap();
    let mut r = runner(64);
    r.run(
        &changes(all_leaves::<windtrain_gear::GearboxConfig>(&[], &[])),
        |ch| {
            let Ok(c) = load_as::<windtrain_gear::GearboxConfig>(&[], &ch) else {
                return Ok(());
            };
            let m = windtrain_gear::GearModel::new(&c).map_err(|e| {
                TestCaseError::fail(format!("validated but no model: {e} ({ch:?})"))
            })?;
            match m.static_solution(c.nominal_carrier_torque_n_m()) {
                Ok(s) => prop_assert!(
                    s.mesh_force_n.iter().chain(&s.sl).all(|x| x.is_finite()),
                    "non-finite static solution for {ch:?}"
                ),
                Err(e) => return Err(TestCaseError::fail(format!("static: {e} ({ch:?})"))),
            }
            match m.modal_analysis() {
                Ok(a) => prop_assert!(a.modes.iter().all(|md| md.frequency_hz.is_finite())),
                Err(e) => prop_assert!(e.to_string().contains("ill-conditioned"), "{e} ({ch:?})"),
            }
            Ok(())
        },
    )
    .unwrap();
}

// ---- regression tests: the validation holes the properties above found ----

fn refusal(sets: &[&str]) -> ConfigError {
    let mut all: Vec<String> = BASE.iter().map(|s| s.to_string()).collect();
    all.extend(sets.iter().map(|s| s.to_string()));
    windtrain_core::load::<Scenario>(None, &all).unwrap_err()
}

/// A wrong type inside a stage section was reported as `gearbox: planet_teeth: ...`, not by the
/// field's dotted path.
#[test]
fn wrong_type_in_a_section_names_the_dotted_path() {
    let e = refusal(&["gearbox.planet_teeth=2.5"]).to_string();
    assert!(e.contains("gearbox.planet_teeth: invalid type"), "{e}");
}

/// A tiny `wind.dt_s` was refused as `wind.duration_s = 1 ...`, a key a scenario may not set.
#[test]
fn too_many_wind_steps_names_the_step() {
    let e = refusal(&["wind.dt_s=1e-300"]);
    assert!(
        matches!(&e, ConfigError::Inconsistent { fields, .. } if fields.contains("wind.dt_s")),
        "{e}"
    );
}

/// `simulation.duration_s = 1e300` was refused as `aero.duration_s`, which a scenario refuses as
/// a key; the bound now sits where the user sets the duration, and the value is in exponent form.
#[test]
fn huge_duration_names_the_simulation_field() {
    let e = refusal(&["simulation.duration_s=1e300"]).to_string();
    assert!(
        e.starts_with("simulation.duration_s = 1e300 is out of range"),
        "{e}"
    );
}

/// A memory limit of a fraction of a MiB validated and then refused every run.
#[test]
fn memory_limit_below_a_mib_is_refused_up_front() {
    let e = refusal(&["wind.memory_limit_mib=1e-300"]).to_string();
    assert!(e.starts_with("wind.memory_limit_mib = 1e-300"), "{e}");
}

/// A 1e-300 N/m mesh validated and then failed in the gear stage (stiffness matrix not positive
/// definite); stiffnesses and masses now have physical bounds.
#[test]
fn gear_stiffness_and_mass_have_physical_bounds() {
    for (set, field) in [
        (
            "gearbox.sun_planet_mesh_n_per_m=1e-300",
            "gearbox.sun_planet_mesh_n_per_m = 1e-300",
        ),
        ("gearbox.sun_mass_kg=1e300", "gearbox.sun_mass_kg = 1e300"),
        (
            "gearbox.ring_support_n_per_m=1e-3",
            "gearbox.ring_support_n_per_m = 0.001",
        ),
    ] {
        let e = refusal(&[set]).to_string();
        assert!(e.starts_with(field), "{e}");
    }
}

/// A 1e300 m overhang validated and gave NaN tower-shadow velocities; a 1e300 W input power
/// validated and failed the load-sharing window after the run.
#[test]
fn overhang_and_input_power_are_bounded() {
    let e = windtrain_core::load::<windtrain_wind::WindConfig>(None, &["overhang_m=1e300".into()])
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("overhang_m = 1e300"), "{e}");
    let e = refusal(&["gearbox.input_power_w=1e300"]).to_string();
    assert!(e.starts_with("gearbox.input_power_w = 1e300"), "{e}");
}

/// A lowest paper-grid stiffness above the highest named only the highest.
#[test]
fn paper_grid_bounds_name_both_fields() {
    let e = refusal(&["study.paper.grid_min_n_per_m=1e300"]);
    assert!(
        matches!(&e, ConfigError::Inconsistent { fields, .. }
            if fields.contains("study.paper.grid_min_n_per_m")
                && fields.contains("study.paper.grid_max_n_per_m")),
        "{e}"
    );
}
