//! Calibration: from target load-sharing values (the paper's Table 3, or a measurement) to a
//! scenario that reproduces them (issue 10).
//!
//! Given targets (the global SL of eq. 40 per mesh type and side, the whole-planet SL, K_gamma),
//! free parameters (scenario field paths with bounds, e.g. `gearbox.te_ring_planet_m[0]` or
//! `gearbox.planet_support_n_per_m`) and a base scenario, [`calibrate`] finds the parameter values
//! that minimise the sum of squared target residuals within the bounds: a projected
//! Levenberg-Marquardt iteration on parameters scaled to [0, 1] (logarithmically for stiffnesses
//! spanning decades), with a forward-difference Jacobian.
//!
//! **Superposition.** The gear model is linear in its error amplitudes (transmission-error
//! amplitudes of eqs. 21-22, pin position errors): with the other parameters fixed, the mesh
//! forces of every integration step are `F(t) = F_0(t) + sum_j a_j G_j(t)`, where `F_0` is the
//! response with the free amplitudes at zero and `G_j` the response per unit amplitude `a_j`. For
//! such "amplitude" parameters the calibration simulates `F_0` and each `G_j` once (per set of the
//! other, "re-simulated", parameters) and evaluates eqs. 39-40 for any amplitudes from the stored
//! forces without integrating again. This is exact for the linear model (contact loss off; a
//! stiffness wave keeps it linear); with `gearbox.contact_loss` on every parameter is
//! re-simulated. Stiffnesses, phases and every other parameter are re-simulated at each
//! evaluation. The forces are taken at every integration step, as the gear stage's eq. 40 is.
//!
//! The result ([`Calibration`]) reports the fitted values, the residual of each target, the
//! values a fresh run of the calibrated scenario achieves (the superposed prediction is checked
//! against it), the sensitivity matrix d target / d parameter at the solution, whether the
//! solution is unique (more parameters than targets, or a rank-deficient Jacobian, is not), and
//! whether the targets are feasible within the bounds; when they are not, the closest reachable
//! values are reported as such, never silently. [`calibrated_toml`] renders the calibrated
//! scenario with a header of targets, fit and residuals.

#![allow(clippy::needless_range_loop)] // index loops mirror the matrix formulas

use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use windtrain_core::{ConfigError, Progress, Validate};
use windtrain_gear::loadsharing::LoadSharingAccumulator;
use windtrain_gear::{
    GearModel, GearSimConfig, MeshKind, PlanetSharing, Recorder, Sample, Side, TorqueSeries,
};

use crate::error::StudyError;
use crate::pipeline::{AeroSeries, aero_stage, gear_stage};
use crate::scenario::{Scenario, lookup};

/// A quantity a calibration can target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Global SL (eq. 40) of one mesh type and helix side.
    Sl(MeshKind, Side),
    /// Whole-planet SL (both helices' forces added) of one mesh type.
    WholePlanet(MeshKind),
    /// K_gamma (IEC 61400-4): the larger whole-planet SL.
    KGamma,
}

impl Quantity {
    /// Every quantity with its name, in the order the names are listed in messages.
    pub const ALL: [(&'static str, Quantity); 7] = [
        ("sp_left", Quantity::Sl(MeshKind::SunPlanet, Side::Left)),
        ("sp_right", Quantity::Sl(MeshKind::SunPlanet, Side::Right)),
        ("rp_left", Quantity::Sl(MeshKind::RingPlanet, Side::Left)),
        ("rp_right", Quantity::Sl(MeshKind::RingPlanet, Side::Right)),
        ("whole_sp", Quantity::WholePlanet(MeshKind::SunPlanet)),
        ("whole_rp", Quantity::WholePlanet(MeshKind::RingPlanet)),
        ("k_gamma", Quantity::KGamma),
    ];

    /// The quantity called `name` (`rp_left`, `whole_sp`, `k_gamma`, ...).
    pub fn from_name(name: &str) -> Option<Quantity> {
        Quantity::ALL
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, q)| *q)
    }

    /// The names accepted, comma separated (for messages).
    pub fn names() -> String {
        Quantity::ALL
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The value of this quantity in a run's load sharing.
    pub fn of(self, ls: &windtrain_gear::GlobalLoadSharing, ps: &PlanetSharing) -> f64 {
        match self {
            Quantity::Sl(m, s) => ls.get(m, s).global_sl,
            Quantity::WholePlanet(m) => ps.whole_planet.get(m).global_sl,
            Quantity::KGamma => ps.k_gamma,
        }
    }
}

/// One target: a quantity name (see [`Quantity::ALL`]) and the value to reproduce (dimensionless).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// `sp_left`, `sp_right`, `rp_left`, `rp_right`, `whole_sp`, `whole_rp` or `k_gamma`.
    pub quantity: String,
    /// Target value, dimensionless (SL >= 1).
    pub value: f64,
}

/// How a free parameter is scaled inside the iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Scale {
    /// Logarithmic when both bounds are positive and span at least a factor 100, else linear.
    #[default]
    Auto,
    /// Linear between the bounds.
    Linear,
    /// Logarithmic between the bounds (both must be positive).
    Log,
}

/// One free parameter: a scenario field path and its bounds, in the field's own unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeParameter {
    /// Dotted field path, with list elements as `name[i]` (`gearbox.te_ring_planet_m[0]`).
    pub path: String,
    /// Lower bound (field unit).
    pub lower: f64,
    /// Upper bound (field unit).
    pub upper: f64,
    /// Starting value (field unit); unset = the base scenario's value, clamped to the bounds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// Scaling inside the iteration.
    #[serde(default)]
    pub scale: Scale,
}

/// What to calibrate: targets, free parameters, the conditions of the target runs and the
/// iteration settings (the `[calibration]`-style file `windtrain calibrate --spec` reads).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrationSpec {
    /// The targets (at least one).
    pub target: Vec<Target>,
    /// The free parameters (at least one).
    pub free: Vec<FreeParameter>,
    /// `path=value` overrides in force while the targets are evaluated and not written to the
    /// calibrated scenario (for example the Table 3 case: no turbulence, no shadow, 4 s).
    pub conditions: Vec<String>,
    /// Largest accepted |achieved - target| of every target, dimensionless (1e-4).
    pub tolerance: f64,
    /// Most Levenberg-Marquardt iterations per start (60).
    pub max_iterations: usize,
    /// Use superposition for amplitude parameters (true; false re-simulates everything).
    pub superpose: bool,
    /// Extra starting points for problems with amplitude parameters only (cheap; 6).
    pub extra_starts: usize,
}

impl Default for CalibrationSpec {
    fn default() -> Self {
        CalibrationSpec {
            target: Vec::new(),
            free: Vec::new(),
            conditions: Vec::new(),
            tolerance: 1e-4,
            max_iterations: 60,
            superpose: true,
            extra_starts: 6,
        }
    }
}

/// The conditions of the paper's Table 3 first row (shear exponent 0, wind shear only: no
/// turbulence, no tower shadow, the paper report's case length from `study.paper`), as `path=value`
/// overrides for [`CalibrationSpec::conditions`].
pub fn paper_table3_conditions(base: &Scenario) -> Vec<String> {
    let p = &base.study.paper;
    let e = crate::paper::TABLE3.effects;
    vec![
        format!("wind.turbulence={}", e.turbulence),
        format!("wind.tower_shadow={}", e.tower_shadow),
        format!("wind.wind_shear={}", e.wind_shear),
        format!(
            "{}={}",
            crate::paper::TABLE3.parameter,
            fmt_num(p.shear_exponents.first().copied().unwrap_or(0.0))
        ),
        format!("simulation.duration_s={}", fmt_num(p.case_duration_s)),
        format!("simulation.transient_s={}", fmt_num(p.case_transient_s)),
    ]
}

/// A number as TOML accepts it (always with a decimal point or exponent).
fn fmt_num(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// A fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FittedParameter {
    /// Field path.
    pub path: String,
    /// Fitted value (field unit).
    pub value: f64,
    /// Starting value of the best start (field unit).
    pub start: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Whether the value sits on a bound (within 1e-6 of the scaled range).
    pub at_bound: bool,
    /// Whether the parameter was evaluated by superposition (amplitude) or by re-simulation.
    pub superposed: bool,
    /// Whether the iteration used a logarithmic scale.
    pub log_scale: bool,
}

/// One target's fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetFit {
    /// Quantity name.
    pub quantity: String,
    /// Target value.
    pub target: f64,
    /// Value a fresh run of the calibrated scenario gives (under the conditions).
    pub achieved: f64,
    /// `achieved - target`.
    pub residual: f64,
    /// Value the iteration predicted (superposed forces); equal to `achieved` to rounding for a
    /// linear model.
    pub predicted: f64,
}

/// The result of a calibration.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Calibration {
    /// The fitted parameters, in the order given.
    pub parameters: Vec<FittedParameter>,
    /// The targets, achieved values and residuals, in the order given.
    pub targets: Vec<TargetFit>,
    /// d target / d parameter at the solution, `[target][parameter]`, per field unit.
    pub sensitivity: Vec<Vec<f64>>,
    /// d target / d (parameter scaled to its bounds, 0..1), `[target][parameter]`: the matrix the
    /// rank and condition number are taken of.
    pub sensitivity_scaled: Vec<Vec<f64>>,
    /// Singular values of `sensitivity_scaled`, largest first.
    pub singular_values: Vec<f64>,
    /// Numerical rank of `sensitivity_scaled` (singular values above 1e-8 of the largest).
    pub rank: usize,
    /// Condition number of `sensitivity_scaled` (largest / smallest singular value; inf if rank
    /// deficient).
    pub condition: f64,
    /// Whether the fitted values are determined by the targets (locally unique).
    pub unique: bool,
    /// Why the solution is or is not unique, in words.
    pub uniqueness: String,
    /// Whether every target is met within the tolerance.
    pub feasible: bool,
    /// In words: met, or infeasible with the closest reachable values.
    pub verdict: String,
    /// Tolerance on every target.
    pub tolerance: f64,
    /// The conditions the targets were evaluated under.
    pub conditions: Vec<String>,
    /// Levenberg-Marquardt iterations (best start).
    pub iterations: usize,
    /// Starting points tried.
    pub starts: usize,
    /// Gear simulations run (including the final check).
    pub simulations: usize,
    /// Target evaluations (simulated or superposed).
    pub evaluations: usize,
    /// Wall time, s.
    pub elapsed_s: f64,
    /// The calibrated scenario: the base with the fitted values (without the conditions).
    pub scenario: Scenario,
}

impl Calibration {
    /// Fitted values as `(path, value)` pairs.
    pub fn values(&self) -> Vec<(String, f64)> {
        self.parameters
            .iter()
            .map(|p| (p.path.clone(), p.value))
            .collect()
    }
}

// ---------------------------------------------------------------------------------------------
// Parameters

/// Field names (the last path step without index) whose values the gear model is linear in:
/// the mesh forces are a linear function of them (eqs. 17 and 21-22). Error sources named
/// `*_error_m`, `*_error_*_m` (tooth thickness), `*runout_m` or `*eccentricity_m` are recognised
/// too; their phases, stiffnesses and presets (`tolerance_grade`) are re-simulated.
pub const AMPLITUDE_FIELDS: &[&str] = &[
    "te_sun_planet_m",
    "te_ring_planet_m",
    "planet_position_error_m",
];

/// Whether the gear model is linear in the field at `path` (an error amplitude).
pub fn is_amplitude_path(path: &str) -> bool {
    let Some(rest) = path.strip_prefix("gearbox.") else {
        return false;
    };
    if rest.contains('.') {
        return false;
    }
    let leaf = rest.split('[').next().unwrap_or(rest);
    AMPLITUDE_FIELDS.contains(&leaf)
        || (leaf.contains("_error_") && leaf.ends_with("_m"))
        || leaf.ends_with("_error_m")
        || leaf.ends_with("runout_m")
        || leaf.ends_with("eccentricity_m")
}

#[derive(Debug, Clone)]
struct Param {
    path: String,
    lower: f64,
    upper: f64,
    log: bool,
    linear: bool,
}

impl Param {
    fn to_u(&self, p: f64) -> f64 {
        let u = if self.log {
            (p / self.lower).ln() / (self.upper / self.lower).ln()
        } else {
            (p - self.lower) / (self.upper - self.lower)
        };
        u.clamp(0.0, 1.0)
    }
    fn value_at(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        if self.log {
            self.lower * (self.upper / self.lower).powf(u)
        } else {
            self.lower + u * (self.upper - self.lower)
        }
    }
    /// dp/du at u.
    fn dp_du(&self, u: f64) -> f64 {
        if self.log {
            self.value_at(u) * (self.upper / self.lower).ln()
        } else {
            self.upper - self.lower
        }
    }
    /// The unit amplitude the superposition basis is simulated with (nonzero, inside the bounds'
    /// magnitude, so the field's own validation accepts it).
    fn unit(&self) -> f64 {
        let m = self.lower.abs().max(self.upper.abs());
        if m > 0.0 { m } else { 1.0 }
    }
}

fn input_err(fields: &[&str], msg: impl Into<String>) -> StudyError {
    StudyError::Config(ConfigError::inconsistent(fields, msg))
}

/// Apply `path=value` conditions to a scenario (strictly re-read and validated).
pub fn with_conditions(base: &Scenario, conditions: &[String]) -> Result<Scenario, StudyError> {
    if conditions.is_empty() {
        return Ok(base.clone());
    }
    let mut tree = base.to_value()?;
    for c in conditions {
        windtrain_core::apply_override(&mut tree, c)?;
    }
    let s: Scenario = serde_json::from_value(tree).map_err(|e| {
        StudyError::Config(ConfigError::Parse {
            source_name: "calibration conditions".into(),
            message: e.to_string(),
        })
    })?;
    s.validate()?;
    Ok(s)
}

fn check_spec(
    base: &Scenario,
    spec: &CalibrationSpec,
) -> Result<(Vec<Quantity>, Vec<Param>), StudyError> {
    if spec.target.is_empty() {
        return Err(input_err(
            &["target"],
            "a calibration needs at least one target",
        ));
    }
    if spec.free.is_empty() {
        return Err(input_err(
            &["free"],
            "a calibration needs at least one free parameter",
        ));
    }
    if !(spec.tolerance > 0.0 && spec.tolerance.is_finite()) {
        return Err(ConfigError::out_of_range("tolerance", spec.tolerance, "(0, inf)").into());
    }
    if spec.max_iterations == 0 || spec.max_iterations > 10_000 {
        return Err(
            ConfigError::out_of_range("max_iterations", spec.max_iterations, "1..=10000").into(),
        );
    }
    let mut quantities = Vec::new();
    for (i, t) in spec.target.iter().enumerate() {
        let q = Quantity::from_name(&t.quantity).ok_or_else(|| {
            input_err(
                &[&format!("target[{i}].quantity")],
                format!(
                    "unknown target `{}`; expected one of {}",
                    t.quantity,
                    Quantity::names()
                ),
            )
        })?;
        if quantities.contains(&q) {
            return Err(input_err(
                &[&format!("target[{i}].quantity")],
                format!("target `{}` is given twice", t.quantity),
            ));
        }
        if !t.value.is_finite() {
            return Err(ConfigError::out_of_range(
                &format!("target[{i}].value ({})", t.quantity),
                t.value,
                "finite numbers",
            )
            .into());
        }
        quantities.push(q);
    }
    let tree = base.to_value()?;
    let mut params = Vec::new();
    for (i, f) in spec.free.iter().enumerate() {
        let field = format!("free[{i}] ({})", f.path);
        if spec.free[..i].iter().any(|g| g.path == f.path) {
            return Err(input_err(&[&field], "the parameter is given twice"));
        }
        if f.path.starts_with("study.") || f.path.starts_with("simulation.") {
            return Err(input_err(
                &[&field],
                "only physical parameters (wind, turbine, aero, gearbox, gear_solver) can be calibrated",
            ));
        }
        if spec
            .conditions
            .iter()
            .any(|c| c.split('=').next().map(str::trim) == Some(f.path.as_str()))
        {
            return Err(input_err(
                &[&field],
                "the parameter is also fixed by a condition",
            ));
        }
        // The field must exist (a list element may lie past the end of a numeric list).
        // An unset option (absent key) may be calibrated too: the strict re-read of the bounds
        // below refuses a name the section does not have.
        let exists = match lookup(&tree, &f.path) {
            Some(Value::Number(_)) => true,
            Some(_) => return Err(input_err(&[&field], "not a numeric field")),
            None => match f.path.rsplit_once('[') {
                Some((list, _)) => matches!(lookup(&tree, list), Some(Value::Array(_))),
                None => f.path.rsplit_once('.').is_some_and(|(parent, _)| {
                    matches!(lookup(&tree, parent), Some(Value::Object(_)))
                }),
            },
        };
        if !exists {
            return Err(StudyError::Config(ConfigError::UnknownField {
                field: f.path.clone(),
                hint: " (no such scenario parameter to calibrate)".into(),
            }));
        }
        if !(f.lower.is_finite() && f.upper.is_finite() && f.lower < f.upper) {
            return Err(input_err(
                &[&field],
                format!(
                    "bounds must be finite with lower < upper (got {} .. {})",
                    f.lower, f.upper
                ),
            ));
        }
        let log = match f.scale {
            Scale::Linear => false,
            Scale::Log => {
                if f.lower <= 0.0 {
                    return Err(input_err(
                        &[&field],
                        "a logarithmic scale needs positive bounds",
                    ));
                }
                true
            }
            Scale::Auto => f.lower > 0.0 && f.upper / f.lower >= 100.0,
        };
        if let Some(s) = f.start
            && !(s >= f.lower && s <= f.upper)
        {
            return Err(ConfigError::out_of_range(
                &format!("free[{i}].start ({})", f.path),
                s,
                &format!("[{}, {}]", f.lower, f.upper),
            )
            .into());
        }
        for v in [f.lower, f.upper] {
            base.with_values(&[(f.path.clone(), v)])
                .map_err(|e| input_err(&[&field], format!("the bound {v} is not accepted: {e}")))?;
        }
        params.push(Param {
            path: f.path.clone(),
            lower: f.lower,
            upper: f.upper,
            log,
            linear: false,
        });
    }
    Ok((quantities, params))
}

// ---------------------------------------------------------------------------------------------
// Evaluation

/// Mesh forces at every integration step.
#[derive(Default)]
struct ForceRecorder {
    time_s: Vec<f64>,
    force: Vec<f64>,
    meshes: usize,
}

impl Recorder for ForceRecorder {
    fn start(&mut self, model: &GearModel, samples: usize) {
        self.meshes = model.layout.meshes();
        self.time_s = Vec::with_capacity(samples);
        self.force = Vec::with_capacity(samples * self.meshes);
    }
    fn record(&mut self, _: &GearModel, s: &Sample<'_>) {
        self.time_s.push(s.time_s);
        self.force.extend_from_slice(s.mesh_force_n);
    }
}

/// Forces of one set of re-simulated parameter values: the response with the free amplitudes at
/// zero and one response per unit amplitude.
struct Basis {
    layout: windtrain_gear::Layout,
    time_s: Vec<f64>,
    window_from_s: f64,
    f0: Vec<f64>,
    /// Per unit amplitude, (F_unit - F_0) / unit.
    g: Vec<Vec<f64>>,
    nominal_torque_n_m: f64,
    mean_torque_n_m: f64,
}

struct Evaluator<'a> {
    base: Scenario,
    params: &'a [Param],
    quantities: &'a [Quantity],
    aero: Option<AeroSeries>,
    cache: Vec<(Vec<u64>, std::sync::Arc<Basis>)>,
    simulations: usize,
    evaluations: usize,
    progress: &'a Progress,
}

impl Evaluator<'_> {
    /// One gear run with every step recorded.
    fn simulate(
        &self,
        values: &[(String, f64)],
    ) -> Result<(ForceRecorder, windtrain_gear::Layout, f64, f64), StudyError> {
        let s = self.base.with_values(values)?;
        let owned;
        let aero = match &self.aero {
            Some(a) => a,
            None => {
                owned = aero_stage(&s, self.progress)?.0;
                &owned
            }
        };
        let cfg = s.stage_configs()?;
        let model = GearModel::new(&cfg.gearbox)?;
        let torque = TorqueSeries {
            time_s: aero.time_s.clone(),
            torque_n_m: aero.hub_torque_n_m.clone(),
        };
        let sim = every_step(&model, &cfg.gear_solver)?;
        let mut rec = ForceRecorder::default();
        let it = windtrain_gear::integrate(&model, &torque, &sim, self.progress, None, &mut rec)?;
        Ok((
            rec,
            model.layout,
            model.config.nominal_carrier_torque_n_m(),
            it.window_mean_torque_n_m,
        ))
    }

    fn basis(&mut self, p: &[f64]) -> Result<std::sync::Arc<Basis>, StudyError> {
        let key: Vec<u64> = self
            .params
            .iter()
            .zip(p)
            .map(|(q, v)| if q.linear { 0 } else { v.to_bits() })
            .collect();
        if let Some((_, b)) = self.cache.iter().find(|(k, _)| *k == key) {
            return Ok(b.clone());
        }
        // Runs: 0 = amplitudes at zero; then one per amplitude parameter at its unit value.
        let fixed: Vec<(String, f64)> = self
            .params
            .iter()
            .zip(p)
            .map(|(q, v)| (q.path.clone(), if q.linear { 0.0 } else { *v }))
            .collect();
        let mut runs = vec![fixed.clone()];
        let lin: Vec<usize> = (0..self.params.len())
            .filter(|&j| self.params[j].linear)
            .collect();
        for &j in &lin {
            let mut v = fixed.clone();
            v[j].1 = self.params[j].unit();
            runs.push(v);
        }
        let this = &*self;
        let results: Vec<_> = runs.par_iter().map(|v| this.simulate(v)).collect();
        self.simulations += results.len();
        let mut results = results.into_iter().collect::<Result<Vec<_>, _>>()?;
        let (r0, layout, nominal, mean_torque) = results.remove(0);
        let g = results
            .into_iter()
            .zip(&lin)
            .map(|((r, ..), &j)| {
                let unit = self.params[j].unit();
                r.force
                    .iter()
                    .zip(&r0.force)
                    .map(|(a, b)| (a - b) / unit)
                    .collect()
            })
            .collect();
        let sim = self.base.stage_configs()?.gear_solver;
        let dt = r0.time_s.get(1).copied().unwrap_or(1.0) - r0.time_s[0];
        let b = std::sync::Arc::new(Basis {
            layout,
            window_from_s: sim.transient_s - 1e-12 * dt,
            time_s: r0.time_s,
            f0: r0.force,
            g,
            nominal_torque_n_m: nominal,
            mean_torque_n_m: mean_torque,
        });
        if self.cache.len() >= 4 {
            self.cache.remove(0);
        }
        self.cache.push((key, b.clone()));
        Ok(b)
    }

    /// The target quantities at parameter values `p` (field units).
    fn eval(&mut self, p: &[f64]) -> Result<Vec<f64>, StudyError> {
        self.progress.check()?;
        self.evaluations += 1;
        let b = self.basis(p)?;
        let amps: Vec<f64> = self
            .params
            .iter()
            .zip(p)
            .filter(|(q, _)| q.linear)
            .map(|(_, v)| *v)
            .collect();
        if b.mean_torque_n_m <= windtrain_gear::simulate::MIN_LOAD_FRACTION * b.nominal_torque_n_m {
            return Err(StudyError::Data(format!(
                "the calibration runs carry no net load (mean carrier torque {:.3e} N m)",
                b.mean_torque_n_m
            )));
        }
        let nm = b.layout.meshes();
        let mut acc = LoadSharingAccumulator::new(&b.layout);
        let mut f = vec![0.0; nm];
        for (k, &t) in b.time_s.iter().enumerate() {
            if t < b.window_from_s {
                continue;
            }
            let i0 = k * nm;
            f.copy_from_slice(&b.f0[i0..i0 + nm]);
            for (a, g) in amps.iter().zip(&b.g) {
                for (fi, gi) in f.iter_mut().zip(&g[i0..i0 + nm]) {
                    *fi += a * gi;
                }
            }
            acc.add(t, &f);
        }
        let (ls, ps) = acc.finish().ok_or_else(|| {
            StudyError::Data(
                "no loaded step in the load-sharing window of a calibration run".into(),
            )
        })?;
        Ok(self.quantities.iter().map(|q| q.of(&ls, &ps)).collect())
    }
}

/// The integrator settings that record every step of the run `sim` describes (the same step).
fn every_step(model: &GearModel, sim: &GearSimConfig) -> Result<GearSimConfig, StudyError> {
    let dt_out = 1.0 / sim.output_rate_hz;
    let target = match sim.step_s {
        Some(h) => h,
        None => sim.step_margin * windtrain_gear::stability_limit(model)?.limit_s,
    };
    let per_out = ((dt_out / target) * (1.0 - 1e-12)).ceil().max(1.0);
    let h = dt_out / per_out;
    let mut s = sim.clone();
    s.step_s = Some(h);
    s.output_rate_hz = 1.0 / h;
    Ok(s)
}

// ---------------------------------------------------------------------------------------------
// Small dense linear algebra (a handful of parameters)

/// Solve A x = b (n x n, row-major) by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    Some(x)
}

/// Singular values of J (m x n), largest first, from the Jacobi eigenvalues of J^T J.
fn singular_values(j: &[Vec<f64>], n: usize) -> Vec<f64> {
    let mut a = vec![vec![0.0; n]; n];
    for r in 0..n {
        for c in 0..n {
            a[r][c] = j.iter().map(|row| row[r] * row[c]).sum();
        }
    }
    for _ in 0..100 {
        let mut off = 0.0;
        for p in 0..n {
            for q in p + 1..n {
                off += a[p][q] * a[p][q];
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
        if off < 1e-30 {
            break;
        }
    }
    let mut sv: Vec<f64> = (0..n).map(|i| a[i][i].max(0.0).sqrt()).collect();
    sv.sort_by(|x, y| y.total_cmp(x));
    sv
}

// ---------------------------------------------------------------------------------------------
// The iteration

struct Fit {
    u: Vec<f64>,
    u_start: Vec<f64>,
    r: Vec<f64>,
    cost: f64,
    iterations: usize,
}

fn cost_of(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

struct Problem<'a, 'b> {
    ev: &'b mut Evaluator<'a>,
    targets: Vec<f64>,
}

impl Problem<'_, '_> {
    fn p_of(&self, u: &[f64]) -> Vec<f64> {
        self.ev
            .params
            .iter()
            .zip(u)
            .map(|(q, u)| q.value_at(*u))
            .collect()
    }
    fn residual(&mut self, u: &[f64]) -> Result<Vec<f64>, StudyError> {
        let p = self.p_of(u);
        let v = self.ev.eval(&p)?;
        Ok(v.iter().zip(&self.targets).map(|(a, t)| a - t).collect())
    }
    /// Forward-difference Jacobian d r / d u (backward at the upper bound).
    fn jacobian(&mut self, u: &[f64], r: &[f64]) -> Result<Vec<Vec<f64>>, StudyError> {
        let n = u.len();
        let m = r.len();
        let mut j = vec![vec![0.0; n]; m];
        for c in 0..n {
            let d = if self.ev.params[c].linear { 1e-6 } else { 1e-4 };
            let d = if u[c] + d > 1.0 { -d } else { d };
            let mut v = u.to_vec();
            v[c] += d;
            let rv = self.residual(&v)?;
            for k in 0..m {
                j[k][c] = (rv[k] - r[k]) / d;
            }
        }
        Ok(j)
    }

    fn levenberg_marquardt(
        &mut self,
        u0: Vec<f64>,
        max_it: usize,
        tol: f64,
    ) -> Result<Fit, StudyError> {
        let n = u0.len();
        let mut u = u0.clone();
        let mut r = self.residual(&u)?;
        let mut cost = cost_of(&r);
        let mut lambda = 1e-3;
        let mut it = 0;
        while it < max_it {
            if r.iter().all(|x| x.abs() <= 1e-3 * tol) {
                break;
            }
            it += 1;
            let j = self.jacobian(&u, &r)?;
            let mut a = vec![vec![0.0; n]; n];
            let mut g = vec![0.0; n];
            for p in 0..n {
                for q in 0..n {
                    a[p][q] = j.iter().map(|row| row[p] * row[q]).sum();
                }
                g[p] = j.iter().zip(&r).map(|(row, rk)| row[p] * rk).sum();
            }
            // Active bounds: a parameter on a bound whose descent direction points outside is held.
            let free: Vec<usize> = (0..n)
                .filter(|&p| !((u[p] <= 0.0 && g[p] > 0.0) || (u[p] >= 1.0 && g[p] < 0.0)))
                .collect();
            if free.is_empty() {
                break;
            }
            let mut accepted = false;
            while lambda < 1e12 {
                let mut aa = vec![vec![0.0; free.len()]; free.len()];
                let mut bb = vec![0.0; free.len()];
                for (x, &p) in free.iter().enumerate() {
                    for (y, &q) in free.iter().enumerate() {
                        aa[x][y] = a[p][q];
                    }
                    aa[x][x] += lambda * a[p][p].max(1e-12);
                    bb[x] = -g[p];
                }
                let Some(step) = solve(aa, bb) else {
                    lambda *= 4.0;
                    continue;
                };
                let mut un = u.clone();
                for (x, &p) in free.iter().enumerate() {
                    un[p] = (u[p] + step[x]).clamp(0.0, 1.0);
                }
                let moved = un
                    .iter()
                    .zip(&u)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                if moved < 1e-12 {
                    lambda *= 4.0;
                    continue;
                }
                let rn = self.residual(&un)?;
                let cn = cost_of(&rn);
                if cn < cost {
                    u = un;
                    r = rn;
                    let improvement = cost - cn;
                    cost = cn;
                    lambda = (lambda / 3.0).max(1e-9);
                    accepted = true;
                    if improvement < 1e-14 * cost.max(1e-30) {
                        it = max_it;
                    }
                    break;
                }
                lambda *= 4.0;
            }
            if !accepted {
                break;
            }
        }
        Ok(Fit {
            u,
            u_start: u0,
            r,
            cost,
            iterations: it,
        })
    }
}

/// Deterministic, well-spread points in [0, 1]^n (Halton sequence, bases 2, 3, 5, ...).
fn halton(i: usize, n: usize) -> Vec<f64> {
    const PRIMES: [usize; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    (0..n)
        .map(|d| {
            let b = PRIMES[d % PRIMES.len()];
            let (mut f, mut r, mut k) = (1.0, 0.0, i + 1);
            while k > 0 {
                f /= b as f64;
                r += f * (k % b) as f64;
                k /= b;
            }
            r
        })
        .collect()
}

/// Calibrate `base` to `spec` (see the module documentation). Gear runs go to the caller's rayon
/// pool; `progress` cancels between and inside runs.
pub fn calibrate(
    base: &Scenario,
    spec: &CalibrationSpec,
    progress: &Progress,
) -> Result<Calibration, StudyError> {
    let t0 = Instant::now();
    base.validate()?;
    let (quantities, mut params) = check_spec(base, spec)?;
    let cond = with_conditions(base, &spec.conditions)?;
    let linear_model = !cond.gearbox.contact_loss;
    for p in &mut params {
        p.linear = spec.superpose && linear_model && is_amplitude_path(&p.path);
    }
    let gear_only = params
        .iter()
        .all(|p| p.path.starts_with("gearbox.") || p.path.starts_with("gear_solver."));
    let aero = if gear_only {
        Some(aero_stage(&cond, progress)?.0)
    } else {
        None
    };
    let tree = base.to_value()?;
    let base_value = |p: &Param| {
        lookup(&tree, &p.path)
            .and_then(Value::as_f64)
            .unwrap_or(0.0)
    };
    let u_first: Vec<f64> = spec
        .free
        .iter()
        .zip(&params)
        .map(|(f, p)| {
            p.to_u(
                f.start
                    .unwrap_or_else(|| base_value(p).clamp(p.lower, p.upper)),
            )
        })
        .collect();
    let mut ev = Evaluator {
        base: cond.clone(),
        params: &params,
        quantities: &quantities,
        aero,
        cache: Vec::new(),
        simulations: 0,
        evaluations: 0,
        progress,
    };
    let targets: Vec<f64> = spec.target.iter().map(|t| t.value).collect();
    let all_linear = params.iter().all(|p| p.linear);
    let n = params.len();
    let mut starts = vec![u_first];
    if all_linear {
        for i in 0..spec.extra_starts {
            starts.push(halton(i, n));
        }
    }
    let mut prob = Problem {
        ev: &mut ev,
        targets: targets.clone(),
    };
    let mut fits = Vec::new();
    for s in &starts {
        fits.push(prob.levenberg_marquardt(s.clone(), spec.max_iterations, spec.tolerance)?);
    }
    let best_i = (0..fits.len())
        .min_by(|&a, &b| fits[a].cost.total_cmp(&fits[b].cost))
        .unwrap_or(0);
    let best = &fits[best_i];
    // Another start that meets the targets as well but elsewhere: the solution is not unique.
    let met = |f: &Fit| f.r.iter().all(|x| x.abs() <= spec.tolerance);
    let elsewhere = fits
        .iter()
        .any(|f| met(f) && met(best) && f.u.iter().zip(&best.u).any(|(a, b)| (a - b).abs() > 1e-2));
    let u = best.u.clone();
    let j = prob.jacobian(&u, &best.r)?;
    let p_best = prob.p_of(&u);
    let predicted: Vec<f64> = best.r.iter().zip(&targets).map(|(r, t)| r + t).collect();
    let m = targets.len();
    let sv = singular_values(&j, n);
    let smax = sv.first().copied().unwrap_or(0.0);
    let rank = sv.iter().filter(|&&s| s > 1e-8 * smax && s > 0.0).count();
    let condition = if rank == n && rank > 0 {
        smax / sv[n - 1]
    } else {
        f64::INFINITY
    };
    let sensitivity: Vec<Vec<f64>> = j
        .iter()
        .map(|row| {
            row.iter()
                .zip(&params)
                .zip(&u)
                .map(|((d, q), u)| d / q.dp_du(*u))
                .collect()
        })
        .collect();
    let on_bound: Vec<bool> = u.iter().map(|u| *u <= 1e-6 || *u >= 1.0 - 1e-6).collect();
    let (unique, uniqueness) = if n > m {
        (
            false,
            format!(
                "not unique: {n} free parameters for {m} targets, so a {}-dimensional family of values fits equally well; fix {} parameter(s) or add targets",
                n - m,
                n - m
            ),
        )
    } else if rank < n {
        (
            false,
            format!(
                "not unique: the sensitivity matrix has rank {rank} < {n} (some parameters do not change the targets, or change them in the same proportion)"
            ),
        )
    } else if elsewhere {
        (
            false,
            "not unique: another starting point met the targets with different values".to_string(),
        )
    } else if condition > 1e8 {
        (
            false,
            format!(
                "practically not unique: condition number {condition:.2e} of the scaled sensitivity matrix"
            ),
        )
    } else {
        (
            true,
            format!(
                "locally unique: rank {rank} = {n} parameters, condition number {condition:.3}"
            ),
        )
    };

    // The calibrated scenario, checked by a fresh run under the conditions (normal output rate).
    let values: Vec<(String, f64)> = params
        .iter()
        .map(|q| q.path.clone())
        .zip(p_best.iter().copied())
        .collect();
    let scenario = base.with_values(&values)?;
    let check = with_conditions(&scenario, &spec.conditions)?;
    let aero_check = match &prob.ev.aero {
        Some(a) => a.clone(),
        None => aero_stage(&check, progress)?.0,
    };
    let g = gear_stage(&check, &aero_check, progress)?;
    let simulations = prob.ev.simulations + 1;
    let evaluations = prob.ev.evaluations;
    let achieved: Vec<f64> = quantities
        .iter()
        .map(|q| q.of(&g.load_sharing, &g.planet_sharing))
        .collect();
    let fits_out: Vec<TargetFit> = spec
        .target
        .iter()
        .zip(&achieved)
        .zip(&predicted)
        .map(|((t, a), pr)| TargetFit {
            quantity: t.quantity.clone(),
            target: t.value,
            achieved: *a,
            residual: a - t.value,
            predicted: *pr,
        })
        .collect();
    let feasible = fits_out.iter().all(|t| t.residual.abs() <= spec.tolerance);
    let verdict = if feasible {
        format!(
            "targets met within {:.1e}: {}",
            spec.tolerance,
            fits_out
                .iter()
                .map(|t| format!("{} {:.5} (target {:.5})", t.quantity, t.achieved, t.target))
                .collect::<Vec<_>>()
                .join(", ")
        )
    } else {
        let bounds: Vec<&str> = params
            .iter()
            .zip(&on_bound)
            .filter(|(_, b)| **b)
            .map(|(p, _)| p.path.as_str())
            .collect();
        format!(
            "INFEASIBLE within the bounds (tolerance {:.1e}): the closest reachable values are {}{}",
            spec.tolerance,
            fits_out
                .iter()
                .map(|t| format!(
                    "{} {:.5} (target {:.5}, residual {:+.2e})",
                    t.quantity, t.achieved, t.target, t.residual
                ))
                .collect::<Vec<_>>()
                .join(", "),
            if bounds.is_empty() {
                String::new()
            } else {
                format!("; parameters on a bound: {}", bounds.join(", "))
            }
        )
    };
    let parameters = params
        .iter()
        .zip(&p_best)
        .zip(&on_bound)
        .map(|((q, v), b)| FittedParameter {
            path: q.path.clone(),
            value: *v,
            start: 0.0,
            lower: q.lower,
            upper: q.upper,
            at_bound: *b,
            superposed: q.linear,
            log_scale: q.log,
        })
        .zip(&best.u_start)
        .map(|(mut f, us)| {
            f.start = params
                .iter()
                .find(|q| q.path == f.path)
                .map(|q| q.value_at(*us))
                .unwrap_or(0.0);
            f
        })
        .collect();
    Ok(Calibration {
        parameters,
        targets: fits_out,
        sensitivity,
        sensitivity_scaled: j,
        singular_values: sv,
        rank,
        condition,
        unique,
        uniqueness,
        feasible,
        verdict,
        tolerance: spec.tolerance,
        conditions: spec.conditions.clone(),
        iterations: best.iterations,
        starts: starts.len(),
        simulations,
        evaluations,
        elapsed_s: t0.elapsed().as_secs_f64(),
        scenario,
    })
}

/// The calibrated scenario as TOML, opened by a comment block with the targets, the conditions,
/// the fitted values, the residuals and the uniqueness verdict.
pub fn calibrated_toml(c: &Calibration, title: &str) -> Result<String, StudyError> {
    let mut h = String::new();
    let line = |h: &mut String, s: &str| {
        for l in s.lines() {
            h.push_str("# ");
            h.push_str(l);
            h.push('\n');
        }
    };
    line(&mut h, title);
    line(
        &mut h,
        &format!(
            "Written by windtrain {} calibrate.",
            env!("CARGO_PKG_VERSION")
        ),
    );
    line(
        &mut h,
        "Targets (achieved by a fresh run of this file under the conditions):",
    );
    for t in &c.targets {
        line(
            &mut h,
            &format!(
                "  {:<9} target {:.5}  achieved {:.5}  residual {:+.2e}",
                t.quantity, t.target, t.achieved, t.residual
            ),
        );
    }
    line(
        &mut h,
        "Conditions of the target runs (not set in this file):",
    );
    for c in &c.conditions {
        line(&mut h, &format!("  {c}"));
    }
    if c.conditions.is_empty() {
        line(&mut h, "  (none)");
    }
    line(&mut h, "Fitted parameters:");
    for p in &c.parameters {
        line(
            &mut h,
            &format!(
                "  {} = {:.6e}  (bounds {:e} .. {:e}{}{})",
                p.path,
                p.value,
                p.lower,
                p.upper,
                if p.at_bound { ", ON A BOUND" } else { "" },
                if p.superposed {
                    ", by superposition"
                } else {
                    ""
                }
            ),
        );
    }
    line(&mut h, &format!("Fit: {}", c.verdict));
    line(&mut h, &format!("Uniqueness: {}", c.uniqueness));
    line(
        &mut h,
        "Sensitivity d target / d parameter (per field unit):",
    );
    for (t, row) in c.targets.iter().zip(&c.sensitivity) {
        line(
            &mut h,
            &format!(
                "  {:<9} {}",
                t.quantity,
                row.iter()
                    .map(|v| format!("{v:+.4e}"))
                    .collect::<Vec<_>>()
                    .join("  ")
            ),
        );
    }
    let body = windtrain_core::to_string(&c.scenario, windtrain_core::ConfigFormat::Toml)?;
    Ok(format!("{h}\n{body}"))
}

/// Write the calibrated scenario (TOML with the header of [`calibrated_toml`]) whole, through
/// `windtrain_core::fsio`.
pub fn write_calibrated(c: &Calibration, path: &Path, title: &str) -> Result<(), StudyError> {
    let text = calibrated_toml(c, title)?;
    windtrain_core::fsio::write_atomic(path, text.as_bytes()).map_err(|e| StudyError::io(path, e))
}

/// Read a calibration spec (TOML or JSON) onto the defaults, strictly (unknown keys are errors
/// naming their path); the checks that need the base scenario run in [`calibrate`].
pub fn read_spec(path: &Path) -> Result<CalibrationSpec, StudyError> {
    Ok(windtrain_core::load::<CalibrationSpec>(Some(path), &[])?)
}

/// A spec's target and free-parameter lists must not be empty; `source` names where they came
/// from (the spec file, or `--target`/`--free`). Front ends call this once the lists are
/// complete, so a spec cut after its tolerance line names its file instead of reporting
/// "invalid scenario: target: ..." (reliability review, defect 18).
pub fn check_spec_lists(spec: &CalibrationSpec, source: &str) -> Result<(), StudyError> {
    for (empty, key, flag) in [
        (spec.target.is_empty(), "target", "--target"),
        (spec.free.is_empty(), "free", "--free"),
    ] {
        if empty {
            return Err(StudyError::Data(format!(
                "{source}: no `{key}` entry ([[{key}]] tables in the spec, or {flag}): a \
                 calibration needs at least one"
            )));
        }
    }
    Ok(())
}

impl Validate for CalibrationSpec {
    /// The checks that need no scenario: tolerance and iteration count.
    fn validate(&self) -> Result<(), ConfigError> {
        windtrain_core::validate::positive("tolerance", self.tolerance, "")?;
        windtrain_core::validate::in_range_usize("max_iterations", self.max_iterations, 1, 10_000)?;
        windtrain_core::validate::in_range_usize("extra_starts", self.extra_starts, 0, 1000)
    }
}

/// Map of the free parameters' fitted values by path (for callers that look values up).
pub fn value_map(c: &Calibration) -> HashMap<String, f64> {
    c.values().into_iter().collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// The reliability review's CB-spec-T30: `paper-calibration.toml` cut after 300 bytes (its
    /// header comments) reads as the default spec, which has no target; the message names the
    /// file and the key (it was `invalid scenario: target: ...`).
    #[test]
    fn a_spec_without_targets_names_its_file() {
        let full = std::fs::read(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../data/scenarios/paper-calibration.toml"),
        )
        .unwrap();
        let dir = std::env::temp_dir().join(format!("windtrain-spec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("s3.toml");
        std::fs::write(&p, &full[..300]).unwrap();
        let spec = read_spec(&p).unwrap();
        let e = check_spec_lists(&spec, &p.display().to_string())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("s3.toml") && e.contains("`target`") && !e.contains("invalid scenario"),
            "{e}"
        );
        std::fs::write(&p, &full).unwrap();
        check_spec_lists(&read_spec(&p).unwrap(), "s3.toml").unwrap();
    }
}
