//! The rotor stage from Python: `TurbineConfig`, `AeroRunConfig`, `Turbine` with steady operating
//! points and Cp/Ct/Cq tables, and time marching through a `WindField` (paper eqs. 37-38).

use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;
use windtrain::aero::{OperatingPoint, Turbine};

use crate::config_class;
use crate::convert::to_py;
use crate::errors::{PyResultExt, config_error};
use crate::runner;
use crate::wind::{PyBtsField, PyWindField};

config_class!(
    PyTurbineConfig,
    "TurbineConfig",
    windtrain::aero::TurbineConfig
);
config_class!(
    PyAeroRunConfig,
    "AeroRunConfig",
    windtrain::aero::AeroRunConfig
);

/// A rotor: blade geometry, polars, speed, pitch and BEM switches (from a `TurbineConfig`).
#[pyclass(module = "windtrain._windtrain", name = "Turbine", frozen)]
pub struct PyTurbine {
    config: windtrain::aero::TurbineConfig,
    inner: Turbine,
    /// What the deck sets that the configuration overrides, for a turbine read from files
    /// (taken when it was loaded; `None` for a built-in one: computed when asked).
    overrides: Option<Vec<windtrain::aero::DeckOverride>>,
}

#[pymethods]
impl PyTurbine {
    /// The turbine of `config` (a `TurbineConfig`, a dict, or None for the paper's rotor).
    #[new]
    #[pyo3(signature = (config = None))]
    fn py_new(config: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let cfg = PyTurbineConfig::extract_arg(config, "config")?;
        check_kind(&cfg.kind)?;
        let inner = cfg.to_turbine().py_err()?;
        // A deck read from files is compared with the configuration now, while the files are
        // there (they may be edited, moved or absent later, e.g. after pickling).
        let overrides = if is_builtin(&cfg.kind) {
            None
        } else {
            Some(cfg.overrides().py_err()?)
        };
        Ok(PyTurbine {
            config: cfg,
            inner,
            overrides,
        })
    }

    /// The configuration this turbine was built from.
    #[getter]
    fn config(&self) -> PyTurbineConfig {
        PyTurbineConfig {
            inner: self.config.clone(),
        }
    }

    /// Turbine name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Number of blades.
    #[getter]
    fn n_blades(&self) -> usize {
        self.inner.n_blades
    }

    /// Rotor (tip) radius, m.
    #[getter]
    fn rotor_radius_m(&self) -> f64 {
        self.inner.rotor_radius_m()
    }

    /// Hub radius, m.
    #[getter]
    fn hub_radius_m(&self) -> f64 {
        self.inner.hub_radius_m
    }

    /// Hub height, m.
    #[getter]
    fn hub_height_m(&self) -> f64 {
        self.inner.hub_height_m
    }

    /// Rotor speed, rpm.
    #[getter]
    fn rotor_speed_rpm(&self) -> f64 {
        self.inner.rotor_speed_rpm
    }

    /// What the turbine deck sets that the configuration overrides: a list of dicts `field`,
    /// `deck`, `used` (empty when the deck runs as it is; the rotor speed is the deck's unless
    /// `rotor_speed_rpm` is given).
    #[getter]
    fn overrides<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match &self.overrides {
            Some(o) => to_py(py, o),
            None => to_py(py, &self.config.overrides().py_err()?),
        }
    }

    /// Swept area, m^2.
    #[getter]
    fn swept_area_m2(&self) -> f64 {
        self.inner.swept_area_m2()
    }

    /// Steady operating point in uniform wind `wind_speed_m_s` (m/s) at the turbine's rotor speed,
    /// or at `rotor_speed_rpm`, or at tip-speed ratio `tsr`; pitch `pitch_deg` (default the
    /// turbine's). A dict: tsr, cp, ct, cq, power_w, torque_n_m, thrust_n, element arrays.
    #[pyo3(signature = (wind_speed_m_s, *, rotor_speed_rpm = None, tsr = None, pitch_deg = None))]
    fn steady_point<'py>(
        &self,
        py: Python<'py>,
        wind_speed_m_s: f64,
        rotor_speed_rpm: Option<f64>,
        tsr: Option<f64>,
        pitch_deg: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        // The same checks as `windtrain rotor` (ranges of the configuration fields, named).
        let op =
            OperatingPoint::resolve(&self.inner, wind_speed_m_s, rotor_speed_rpm, tsr, pitch_deg)
                .py_err()?;
        let t = &self.inner;
        let r = py
            .detach(|| windtrain::aero::steady_point(t, &op))
            .py_err()?;
        crate::convert::wrap(to_py(py, &r)?, "SteadyPoint")
    }

    /// Cp, Ct, Cq over tip-speed ratios `tsr` (rows) and pitch angles `pitch_deg` (columns) at
    /// `wind_speed_m_s`; a dict with (n_tsr, n_pitch) arrays. In parallel on `n_threads`.
    #[pyo3(signature = (tsr, pitch_deg, *, wind_speed_m_s = 11.0, n_threads = None, progress = false))]
    fn performance_table<'py>(
        &self,
        py: Python<'py>,
        tsr: PyArrayLike1<'py, f64, AllowTypeChange>,
        pitch_deg: PyArrayLike1<'py, f64, AllowTypeChange>,
        wind_speed_m_s: f64,
        n_threads: Option<i64>,
        progress: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        // Empty, non-finite and out-of-range values are refused by `performance_table`, named.
        let tsr = tsr.as_array().to_vec();
        let pitch = pitch_deg.as_array().to_vec();
        let threads = runner::threads_arg(n_threads)?;
        let t = &self.inner;
        let r = runner::run(py, "Cp table", threads, progress, |p| {
            p.add_total((tsr.len() * pitch.len()) as u64);
            windtrain::aero::performance_table_with(t, wind_speed_m_s, &tsr, &pitch, p)
        })?
        .py_err()?;
        let d = to_py(py, &r)?;
        d.set_item("rosco_text", r.to_rosco())?;
        crate::convert::wrap(d, "PerformanceTable")
    }

    /// Time-march the rotor through `field` (a `WindField`) with `run` (an `AeroRunConfig`, a
    /// dict, or None: defaults, with the duration clipped to the field's); a dict of arrays.
    #[pyo3(signature = (field, run = None, *, n_threads = None, progress = false))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        field: &Bound<'py, PyAny>,
        run: Option<&Bound<'py, PyAny>>,
        n_threads: Option<i64>,
        progress: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let explicit = run.is_some_and(|r| !r.is_none());
        let mut cfg = PyAeroRunConfig::extract_arg(run, "run")?;
        let f: &(dyn windtrain::wind::Inflow + Sync) = if let Ok(w) = field.cast::<PyWindField>() {
            &w.get().inner
        } else if let Ok(b) = field.cast::<PyBtsField>() {
            &b.get().inner
        } else {
            return Err(config_error(
                Some("field"),
                "field must be a WindField or a BtsField",
            ));
        };
        // Without a run: the defaults, clipped to the time the field covers without repeating
        // (nt dt periodic, (nt - 1) dt for a non-periodic .bts). An explicit run is checked as
        // given: past the field's end it is an error unless run.wind_wrap.
        let span = f.extent().map_or(0.0, |e| e.duration_s - cfg.start_time_s);
        if !explicit && span > 0.0 {
            cfg.duration_s = cfg.duration_s.min(span);
        }
        let threads = runner::threads_arg(n_threads)?;
        let t = &self.inner;
        let r = runner::run(py, "rotor", threads, progress, |p| {
            windtrain::aero::simulate(t, f, &cfg, p)
        })?
        .py_err()?;
        crate::errors::warn_all(py, &r.warnings)?;
        crate::convert::wrap(to_py(py, &r)?, "RotorRun")
    }

    fn __repr__(&self) -> String {
        let over: Vec<String> = self
            .overrides
            .clone()
            .or_else(|| self.config.overrides().ok())
            .unwrap_or_default()
            .iter()
            .map(|o| format!("{}={} (deck {})", o.field, o.used, o.deck))
            .collect();
        format!(
            "Turbine(name={:?}, n_blades={}, rotor_radius_m={:.3}, rotor_speed_rpm={}{}; \
             overridden: {})",
            self.inner.name,
            self.inner.n_blades,
            self.inner.rotor_radius_m(),
            self.inner.rotor_speed_rpm,
            if self.config.rotor_speed_rpm.is_none() {
                " (deck)"
            } else {
                ""
            },
            if over.is_empty() {
                "nothing".to_string()
            } else {
                over.join(", ")
            }
        )
    }

    /// Pickles as its configuration; a turbine read from files (an OpenFAST deck, a turbine
    /// TOML and its polar files) carries its data too, so it unpickles where those files do not
    /// exist (a Dask or Ray worker) and later edits to them do not change it.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, pyo3::types::PyBytes>,))> {
        let me = slf.get();
        let st = if is_builtin(&me.config.kind) {
            crate::config::state(&me.config)?
        } else {
            let state = TurbineState {
                config: me.config.clone(),
                turbine: TurbineData::of(&me.inner),
                overrides: me.overrides.clone(),
            };
            serde_json::to_vec(&state).map_err(|e| config_error(None, e.to_string()))?
        };
        Ok((
            slf.get_type().getattr("_from_state")?,
            (pyo3::types::PyBytes::new(slf.py(), &st),),
        ))
    }

    /// Rebuild from pickle state (JSON bytes: the configuration, or the configuration with the
    /// turbine's data for a file-based turbine).
    #[staticmethod]
    fn _from_state(state: &[u8]) -> PyResult<Self> {
        let v: serde_json::Value = serde_json::from_slice(state)
            .map_err(|e| config_error(None, format!("pickle state: {e}")))?;
        if v.get("turbine").is_some() && v.get("config").is_some() {
            let st: TurbineState = serde_json::from_value(v)
                .map_err(|e| config_error(None, format!("pickle state: {e}")))?;
            windtrain::core::Validate::validate(&st.config).py_err()?;
            let inner = st.turbine.build().py_err()?;
            return Ok(PyTurbine {
                config: st.config,
                inner,
                overrides: st.overrides,
            });
        }
        let cfg: windtrain::aero::TurbineConfig = crate::config::from_state(state)?;
        let inner = cfg.to_turbine().py_err()?;
        Ok(PyTurbine {
            config: cfg,
            inner,
            overrides: None,
        })
    }
}

/// A `kind` that is neither a built-in turbine nor a file but reads as a name (no extension, no
/// folder: `"NREL5MW"`, `"iea15mw"`) is a `ConfigError` listing the built-ins, not the
/// `OSError` of reading a file of that name.
fn check_kind(kind: &str) -> PyResult<()> {
    let p = std::path::Path::new(kind);
    if is_builtin(kind) || p.extension().is_some() || p.components().count() > 1 || p.exists() {
        return Ok(());
    }
    let hint = ["paper", "nrel5mw"]
        .into_iter()
        .find(|b| b.eq_ignore_ascii_case(kind.trim()))
        .map(|b| format!(" (did you mean \"{b}\"?)"))
        .unwrap_or_default();
    Err(config_error(
        Some("kind"),
        format!(
            "kind = {kind:?} is not a built-in turbine{hint}: use \"paper\", \"nrel5mw\" or the \
             path of a turbine file (an OpenFAST .fst or a turbine .toml)"
        ),
    ))
}

/// Whether a turbine kind is built into the library (no files to carry in a pickle).
fn is_builtin(kind: &str) -> bool {
    matches!(kind, "paper" | "nrel5mw")
}

/// The pickle state of a file-based turbine: its configuration, its data, and what the deck
/// set that the configuration overrides (the deck is not there to read again).
#[derive(serde::Serialize, serde::Deserialize)]
struct TurbineState {
    config: windtrain::aero::TurbineConfig,
    turbine: TurbineData,
    overrides: Option<Vec<windtrain::aero::DeckOverride>>,
}

/// Every number of a [`Turbine`], floats as their IEEE bit patterns so the round trip is exact
/// (JSON text parsing is only best-effort to the last bit).
#[derive(serde::Serialize, serde::Deserialize)]
struct TurbineData {
    name: String,
    provenance: String,
    n_blades: usize,
    /// hub_radius_m, tip_radius_m, hub_height_m, overhang_m, tilt_rad, cone_rad, rho_kg_m3,
    /// rotor_speed_rpm, pitch_rad.
    scalars: Vec<u64>,
    switches: windtrain::aero::BemSwitches,
    r_m: Vec<u64>,
    chord_m: Vec<u64>,
    twist_rad: Vec<u64>,
    polar_index: Vec<usize>,
    polars: Vec<PolarData>,
    /// rotor_inertia_kg_m2, generator_inertia_kg_m2, gearbox_ratio, gearbox_efficiency,
    /// generator_efficiency, rated_power_w, rated_rotor_speed_rpm.
    drivetrain: Option<Vec<u64>>,
}

/// One polar of [`TurbineData`] (angles in rad).
#[derive(serde::Serialize, serde::Deserialize)]
struct PolarData {
    name: String,
    alpha_rad: Vec<u64>,
    cl: Vec<u64>,
    cd: Vec<u64>,
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn floats(v: &[u64]) -> Vec<f64> {
    v.iter().map(|b| f64::from_bits(*b)).collect()
}

impl TurbineData {
    fn of(t: &Turbine) -> Self {
        TurbineData {
            name: t.name.clone(),
            provenance: t.provenance.clone(),
            n_blades: t.n_blades,
            scalars: bits(&[
                t.hub_radius_m,
                t.tip_radius_m,
                t.hub_height_m,
                t.overhang_m,
                t.tilt_rad,
                t.cone_rad,
                t.rho_kg_m3,
                t.rotor_speed_rpm,
                t.pitch_rad,
            ]),
            switches: t.switches,
            r_m: bits(&t.blade.r_m),
            chord_m: bits(&t.blade.chord_m),
            twist_rad: bits(&t.blade.twist_rad),
            polar_index: t.blade.polar_index.clone(),
            polars: t
                .blade
                .polars
                .iter()
                .map(|p| PolarData {
                    name: p.name.clone(),
                    alpha_rad: bits(&p.alpha_rad),
                    cl: bits(&p.cl),
                    cd: bits(&p.cd),
                })
                .collect(),
            drivetrain: t.drivetrain.as_ref().map(|d| {
                bits(&[
                    d.rotor_inertia_kg_m2,
                    d.generator_inertia_kg_m2,
                    d.gearbox_ratio,
                    d.gearbox_efficiency,
                    d.generator_efficiency,
                    d.rated_power_w,
                    d.rated_rotor_speed_rpm,
                ])
            }),
        }
    }

    /// The turbine back, validated as a loaded one is (a crafted state is an error, not a
    /// panic).
    fn build(self) -> Result<Turbine, windtrain::aero::AeroError> {
        let bad = |what: &str| {
            windtrain::aero::AeroError::Config(windtrain::core::ConfigError::inconsistent(
                &["state"],
                format!("pickle state of a Turbine: {what}"),
            ))
        };
        let s = floats(&self.scalars);
        let [
            hub_radius_m,
            tip_radius_m,
            hub_height_m,
            overhang_m,
            tilt_rad,
            cone_rad,
            rho_kg_m3,
            rotor_speed_rpm,
            pitch_rad,
        ] = s[..]
        else {
            return Err(bad("9 scalars expected"));
        };
        let drivetrain = match self.drivetrain {
            None => None,
            Some(d) => {
                let [a, b, c, e, f, g, h] = floats(&d)[..] else {
                    return Err(bad("7 drivetrain values expected"));
                };
                Some(windtrain::aero::Drivetrain {
                    rotor_inertia_kg_m2: a,
                    generator_inertia_kg_m2: b,
                    gearbox_ratio: c,
                    gearbox_efficiency: e,
                    generator_efficiency: f,
                    rated_power_w: g,
                    rated_rotor_speed_rpm: h,
                    // not pickled: a restored turbine has a rigid shaft and the default
                    // controller file
                    torsional_stiffness_n_m_per_rad: None,
                    torsional_damping_n_m_s_per_rad: 0.0,
                    generator_dof: true,
                    controller_file: None,
                })
            }
        };
        let polars = self
            .polars
            .into_iter()
            .map(|p| {
                windtrain::aero::Polar::new(
                    p.name,
                    floats(&p.alpha_rad),
                    floats(&p.cl),
                    floats(&p.cd),
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        let t = Turbine {
            name: self.name,
            provenance: self.provenance,
            n_blades: self.n_blades,
            hub_radius_m,
            tip_radius_m,
            hub_height_m,
            overhang_m,
            tilt_rad,
            cone_rad,
            rho_kg_m3,
            blade: windtrain::aero::Blade {
                r_m: floats(&self.r_m),
                chord_m: floats(&self.chord_m),
                twist_rad: floats(&self.twist_rad),
                polar_index: self.polar_index,
                polars,
            },
            rotor_speed_rpm,
            pitch_rad,
            switches: self.switches,
            drivetrain,
        };
        t.validate()?;
        Ok(t)
    }
}

/// Add this module's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTurbineConfig>()?;
    m.add_class::<PyAeroRunConfig>()?;
    m.add_class::<PyTurbine>()?;
    Ok(())
}
