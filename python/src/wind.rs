//! The wind stage from Python: `WindConfig`, `generate_wind` and the `WindField` it returns.
//!
//! Arrays follow openfast-io's `TurbSimFile`: velocities as (3, nt, ny, nz) with components
//! (u, v, w), then time, lateral y, height z. `WindField.fluctuations` is a read-only float32 view
//! of the Rust buffer (no copy; the array keeps the field alive); `WindField.u` is a read-only
//! view of the total velocities, computed on first access and kept with the field.

use numpy::ndarray::{Array4, ArrayView4};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArray4, PyArrayLikeDyn, PyArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use windtrain::wind::{BtsField, Inflow, WindConfig, WindError, WindField};

use crate::config_class;
use crate::convert::to_py;
use crate::errors::{PyResultExt, SimulationError, config_error};
use crate::runner;

config_class!(PyWindConfig, "WindConfig", windtrain::wind::WindConfig);

/// A generated turbulent wind field on the rotor-plane grid, with the analytic mean flow.
#[pyclass(module = "windtrain._windtrain", name = "WindField", frozen)]
pub struct PyWindField {
    /// The Rust field.
    pub inner: WindField,
    /// Total velocities at the nodes (no tower shadow), (3, nt, ny, nz), made on first `u`.
    totals: std::sync::OnceLock<(Vec<f32>, usize)>,
}

impl PyWindField {
    /// Wrap a Rust field.
    pub fn new(inner: WindField) -> Self {
        PyWindField {
            inner,
            totals: std::sync::OnceLock::new(),
        }
    }
}

/// A number in at most 6 significant digits for a repr (`0.1` for the f32 `0.10000000149`).
fn short(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    s.to_string()
}

/// Refuse "fluctuations" whose mean is nearer the configured mean speed than zero: total
/// velocities (e.g. `xarray.open_dataset("field.nc").u`) given by mistake, which would add the
/// mean flow twice. A turbulent component's mean over the whole box is a small fraction of its
/// sigma, itself well below half the mean speed for any IEC class, so no real field is refused.
fn check_zero_mean(data: &[f32], mean_speed_m_s: f64) -> PyResult<()> {
    let per = data.len() / 3;
    if per == 0 {
        return Ok(());
    }
    for (c, name) in ["u", "v", "w"].iter().enumerate() {
        let sum: f64 = data[c * per..(c + 1) * per]
            .iter()
            .map(|&x| f64::from(x))
            .sum();
        let mean = sum / per as f64;
        if mean.abs() > 0.5 * mean_speed_m_s {
            return Err(config_error(
                Some("fluctuations"),
                format!(
                    "invalid argument `fluctuations`: the {name} component has mean {mean:.4} m/s, \
                     more than half the mean speed {mean_speed_m_s} m/s; fluctuations have about \
                     zero mean (from_arrays adds the mean flow). For total velocities, as \
                     to_xarray() and write(\".nc\") hold them, use WindField.from_xarray or \
                     windtrain.read_wind"
                ),
            ));
        }
    }
    Ok(())
}

/// A read-only numpy view of `data` shaped `shape`, kept alive by `owner`.
fn readonly_view<'py>(
    owner: Bound<'py, PyAny>,
    shape: (usize, usize, usize, usize),
    data: &[f32],
) -> PyResult<Bound<'py, PyArray4<f32>>> {
    let view = ArrayView4::from_shape(shape, data)
        .map_err(|e| SimulationError::new_err(format!("field layout: {e}")))?;
    let py = owner.py();
    // SAFETY: the buffer belongs to a frozen pyclass object that never mutates it (no `&mut`
    // access; a `OnceLock` is written once, before any view of it exists) and that is kept alive
    // as the array's base object.
    let arr = unsafe { PyArray4::borrow_from_array(&view, owner) };
    // A shared buffer must not be written through numpy.
    let kw = PyDict::new(py);
    kw.set_item("write", false)?;
    arr.call_method("setflags", (), Some(&kw))?;
    Ok(arr)
}

#[pymethods]
impl PyWindField {
    /// The configuration the field was generated from.
    #[getter]
    fn config(&self) -> PyWindConfig {
        PyWindConfig {
            inner: self.inner.config().clone(),
        }
    }

    /// Shape (3, nt, ny, nz) of the velocity arrays.
    #[getter]
    fn shape(&self) -> (usize, usize, usize, usize) {
        let [c, nt, ny, nz] = self.inner.shape();
        (c, nt.max(1), ny, nz)
    }

    /// Lateral grid coordinates y, m (TurbSim's convention: positive to the left looking downwind).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.y_m().to_vec().into_pyarray(py)
    }

    /// Grid heights z above the ground, m.
    #[getter]
    fn z<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.z_m().to_vec().into_pyarray(py)
    }

    /// Sample times t, s (one sample at 0 when turbulence is off).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let nt = self.inner.grid().nt.max(1);
        let dt = self.inner.dt_s();
        (0..nt)
            .map(|k| k as f64 * dt)
            .collect::<Vec<f64>>()
            .into_pyarray(py)
    }

    /// Time step, s.
    #[getter]
    fn dt_s(&self) -> f64 {
        self.inner.dt_s()
    }

    /// Mean wind speed at hub height, m/s.
    #[getter]
    fn hub_mean_speed_m_s(&self) -> f64 {
        self.inner.hub_mean_speed_m_s()
    }

    /// Turbulent fluctuations u', v', w', m/s, float32 (3, nt, ny, nz): a read-only view of the
    /// Rust buffer (no copy). Zero-size along nt when turbulence is off.
    #[getter]
    fn fluctuations<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray4<f32>>> {
        let f = &slf.get().inner;
        let [c, nt, ny, nz] = f.shape();
        let data = f.fluctuations();
        let nt = if data.is_empty() { 0 } else { nt };
        readonly_view(slf.clone().into_any(), (c, nt, ny, nz), data)
    }

    /// Total velocity at the grid nodes, m/s, float32 (3, nt, ny, nz): fluctuations plus the
    /// sheared mean, plus the tower shadow if `tower_shadow` (a new array).
    #[pyo3(signature = (*, tower_shadow = false))]
    fn velocity_grid<'py>(
        &self,
        py: Python<'py>,
        tower_shadow: bool,
    ) -> PyResult<Bound<'py, PyArray4<f32>>> {
        let (data, nt) = py.detach(|| self.inner.node_totals(tower_shadow));
        let [c, _, ny, nz] = self.inner.shape();
        let a = Array4::from_shape_vec((c, nt, ny, nz), data)
            .map_err(|e| SimulationError::new_err(format!("field layout: {e}")))?;
        Ok(a.into_pyarray(py))
    }

    /// Total velocity at the grid nodes without tower shadow, (3, nt, ny, nz), m/s, float32,
    /// like openfast-io's `TurbSimFile["u"]`: a read-only view, computed once on first access and
    /// kept with the field (so `field.u[0, k, j, i]` costs nothing; `.copy()` for a writable one).
    #[getter]
    fn u<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray4<f32>>> {
        let me = slf.get();
        let py = slf.py();
        let (data, nt) = match me.totals.get() {
            Some(t) => t,
            None => {
                let t = py.detach(|| me.inner.node_totals(false));
                // Another thread may have filled it meanwhile; either value is the same.
                let _ = me.totals.set(t);
                me.totals
                    .get()
                    .ok_or_else(|| SimulationError::new_err("wind totals missing"))?
            }
        };
        let [c, _, ny, nz] = me.inner.shape();
        readonly_view(slf.clone().into_any(), (c, *nt, ny, nz), data)
    }

    /// Velocity [u, v, w] in m/s at points (y_m, z_m, t_s) (broadcast together), including shear
    /// and tower shadow as configured; shape `broadcast_shape + (3,)`.
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        y_m: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        z_m: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        t_s: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyAny>> {
        query(py, &self.inner, y_m, z_m, t_s)
    }

    /// Achieved statistics of the total velocity at the hub (mean, std, <u'w'>, TI), a dict.
    fn hub_statistics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.inner.hub_statistics())
    }

    /// What the synthesis did (path, timings, memory, target statistics), a dict.
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, self.inner.report())
    }

    /// An xarray Dataset with u, v, w on (time, y, z) and `units` attributes (needs xarray).
    fn to_xarray<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("windtrain._xarray")?
            .call_method1("wind_to_xarray", (slf,))
    }

    /// Write a TurbSim `.bts` (ID 8 if `periodic`, else 7): totals = turbulence + shear, like
    /// TurbSim (the tower shadow is applied by the aerodynamics, not stored).
    /// A file that a recorded result in the folder lists (a run's `wind.bts`) is replaced only
    /// with `overwrite=True`.
    #[pyo3(signature = (path, *, periodic = true, overwrite = false))]
    fn write_bts(
        &self,
        py: Python<'_>,
        path: std::path::PathBuf,
        periodic: bool,
        overwrite: bool,
    ) -> PyResult<()> {
        crate::outdir::check_file(&path, "wind field", overwrite)?;
        let f = &self.inner;
        py.detach(|| windtrain::wind::write_bts(f, &path, periodic))
            .py_err()
    }

    /// Write the field in the format the path's extension names: `.bts` (TurbSim, periodic),
    /// `.npz` (numpy), `.nc` (netCDF with CF names and units, through xarray), or a name without
    /// extension or ending in `/` (a HAWC2 folder of u.bin, v.bin, w.bin), by the wind crate's
    /// format table (`windtrain_wind::FileFormat`, the CLI's too). Any other extension is a
    /// ValueError naming the known ones.
    /// Returns the format's name (`"bts"`, `"npz"`, `"netcdf"`, `"hawc2"`). The HAWC2 folder
    /// records a `wind` result of the field's configuration (a folder holding another kind of
    /// result or another field's is refused unless `overwrite`); a single file that a recorded
    /// result in its folder lists is replaced only with `overwrite=True`.
    #[pyo3(signature = (path, *, overwrite = false))]
    fn write(slf: &Bound<'_, Self>, path: std::path::PathBuf, overwrite: bool) -> PyResult<String> {
        use windtrain::wind::FileFormat;
        let py = slf.py();
        // The wind crate's one table (the CLI's too): unknown extensions are a ValueError there.
        let format = FileFormat::from_path(&path).py_err()?;
        let f = &slf.get().inner;
        if format == FileFormat::Hawc2 {
            let dir = crate::outdir::open(&path, "wind", f.config(), overwrite)?;
            py.detach(|| windtrain::wind::write_hawc2(f, &path))
                .py_err()?;
            crate::outdir::finish(dir, &["u.bin", "v.bin", "w.bin", "windtrain.hawc"])?;
            return Ok(format.name().into());
        }
        crate::outdir::check_file(&path, "wind field", overwrite)?;
        match format {
            FileFormat::Bts => py
                .detach(|| windtrain::wind::write_bts(f, &path, true))
                .py_err()?,
            FileFormat::Npz => py
                .detach(|| windtrain::wind::write_npz(f, &path))
                .py_err()?,
            FileFormat::NetCdf => {
                py.import("windtrain._xarray")?
                    .call_method1("write_netcdf", (slf, path))?;
            }
            // Written above.
            FileFormat::Hawc2 => {}
        }
        Ok(format.name().into())
    }

    fn __repr__(&self) -> String {
        let [_, nt, ny, nz] = self.inner.shape();
        format!(
            "WindField(nt={nt}, ny={ny}, nz={nz}, dt_s={}, hub_mean_speed_m_s={}, seed={})",
            short(self.inner.dt_s()),
            short(self.inner.hub_mean_speed_m_s()),
            self.inner.config().seed
        )
    }

    /// A field from your own fluctuations u', v', w' in m/s, array of shape (3, nt, ny, nz) with
    /// nt = duration_s / dt_s, ny = grid_ny, nz = grid_nz of `config` (a `WindConfig`, a dict of
    /// overrides, or None), plus `config`'s mean flow (shear, tower shadow). The array is copied
    /// as float32; a wrong shape or a non-finite value raises ValueError naming `fluctuations`.
    #[staticmethod]
    fn from_arrays(
        config: Option<&Bound<'_, PyAny>>,
        fluctuations: PyArrayLikeDyn<'_, f32, AllowTypeChange>,
    ) -> PyResult<Self> {
        let cfg = PyWindConfig::extract_arg(config, "config")?;
        let a = fluctuations.as_array();
        let want = [3, cfg.n_steps(), cfg.grid_ny, cfg.grid_nz];
        if a.shape() != want {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "invalid argument `fluctuations`: shape {:?}, but config needs (3, nt, ny, nz) = \
                 {want:?} (nt = duration_s / dt_s)",
                a.shape()
            )));
        }
        // Logical (C) order whatever the memory layout.
        let data: Vec<f32> = a.iter().copied().collect();
        check_zero_mean(&data, cfg.mean_speed_m_s)?;
        let f = WindField::from_fluctuations(&cfg, data).map_err(|e| match e {
            WindError::InvalidArgument { message, .. } => WindError::InvalidArgument {
                argument: "fluctuations".into(),
                message,
            },
            other => other,
        });
        Ok(PyWindField::new(f.py_err()?))
    }

    /// A field from an xarray Dataset of total velocities `u`, `v`, `w` on (time, y, z), as
    /// `to_xarray()` gives it or `xarray.open_dataset` reads a `write("x.nc")` file; `config`
    /// (a `WindConfig` or dict) defaults to the Dataset's `windtrain_config` attribute. The
    /// configuration's mean flow is taken off, so the field's `u` equals the Dataset's `u`.
    #[staticmethod]
    #[pyo3(signature = (dataset, config = None))]
    fn from_xarray<'py>(
        py: Python<'py>,
        dataset: &Bound<'py, PyAny>,
        config: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        py.import("windtrain._xarray")?
            .call_method1("wind_from_dataset", (dataset, config))
    }

    /// Pickles as its configuration: unpickling regenerates the field, which is bit-identical
    /// for the same configuration and seed (on any thread count). A field built with
    /// `from_arrays` pickles as its configuration and arrays.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let py = slf.py();
        let f = &slf.get().inner;
        if f.report().path == windtrain::wind::SynthesisPath::User {
            let a = Self::fluctuations(slf)?.call_method0("copy")?;
            let cfg = PyWindConfig {
                inner: f.config().clone(),
            };
            return Ok((
                slf.get_type().getattr("from_arrays")?,
                (cfg, a).into_pyobject(py)?.into_any(),
            ));
        }
        let st = crate::config::state(f.config())?;
        Ok((
            slf.get_type().getattr("_from_state")?,
            (pyo3::types::PyBytes::new(py, &st),)
                .into_pyobject(py)?
                .into_any(),
        ))
    }

    /// Rebuild from pickle state (the configuration as JSON bytes) by regenerating.
    #[staticmethod]
    fn _from_state(py: Python<'_>, state: &[u8]) -> PyResult<Self> {
        let cfg: WindConfig = crate::config::from_state(state)?;
        let f = runner::run(py, "wind", None, false, |p| {
            windtrain::wind::generate(&cfg, p)
        })?
        .py_err()?;
        Ok(PyWindField::new(f))
    }
}

/// A wind field read from a TurbSim `.bts` file: total velocities on a grid.
#[pyclass(module = "windtrain._windtrain", name = "BtsField", frozen)]
pub struct PyBtsField {
    /// The Rust field.
    pub inner: BtsField,
}

#[pymethods]
impl PyBtsField {
    /// Shape (3, nt, ny, nz) of the velocity array.
    #[getter]
    fn shape(&self) -> (usize, usize, usize, usize) {
        let g = &self.inner.grid;
        (3, g.nt, g.ny(), g.nz())
    }

    /// Lateral grid coordinates y, m.
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.grid.y_m.clone().into_pyarray(py)
    }

    /// Grid heights z, m.
    #[getter]
    fn z<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.grid.z_m.clone().into_pyarray(py)
    }

    /// Sample times t, s.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = &self.inner.grid;
        (0..g.nt)
            .map(|k| k as f64 * g.dt_s)
            .collect::<Vec<f64>>()
            .into_pyarray(py)
    }

    /// Time step, s.
    #[getter]
    fn dt_s(&self) -> f64 {
        self.inner.grid.dt_s
    }

    /// Hub-height mean speed from the header, m/s.
    #[getter]
    fn hub_mean_speed_m_s(&self) -> f64 {
        self.inner.hub_speed_m_s
    }

    /// Hub height from the header, m.
    #[getter]
    fn hub_height_m(&self) -> f64 {
        self.inner.hub_height_m
    }

    /// 7 (non-periodic) or 8 (periodic).
    #[getter]
    fn file_id(&self) -> i16 {
        self.inner.file_id
    }

    /// The file's description text.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// Total velocity, m/s, float32 (3, nt, ny, nz): a read-only view of the Rust buffer.
    #[getter]
    fn u<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray4<f32>>> {
        let f = &slf.get().inner;
        let g = &f.grid;
        readonly_view(slf.clone().into_any(), (3, g.nt, g.ny(), g.nz()), &f.data)
    }

    /// Velocity [u, v, w] in m/s at points (interpolated; broadcast), shape `shape + (3,)`.
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        y_m: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        z_m: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        t_s: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyAny>> {
        query(py, &self.inner, y_m, z_m, t_s)
    }

    /// An xarray Dataset with u, v, w on (time, y, z) (needs xarray).
    fn to_xarray<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("windtrain._xarray")?
            .call_method1("wind_to_xarray", (slf,))
    }

    fn __repr__(&self) -> String {
        let g = &self.inner.grid;
        format!(
            "BtsField(nt={}, ny={}, nz={}, dt_s={}, hub_mean_speed_m_s={})",
            g.nt,
            g.ny(),
            g.nz(),
            short(g.dt_s),
            short(self.inner.hub_speed_m_s)
        )
    }

    /// Pickles as the `.bts` bytes (header, grid, tower points, description) followed by the
    /// velocities as float32 bits, so the round trip is exact (re-encoding the decoded values as
    /// int16 levels alone changed up to 2e-6 m/s).
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, pyo3::types::PyBytes>,))> {
        let f = &slf.get().inner;
        let bts = windtrain::wind::io::bts::encode_bts_with_tower(
            &f.grid,
            &f.data,
            &f.tower,
            f.hub_speed_m_s,
            f.hub_height_m,
            f.file_id == 8,
            &f.description,
        );
        let mut st = Vec::with_capacity(12 + bts.len() + 4 * (f.data.len() + f.tower.len()));
        st.extend_from_slice(BTS_STATE_MAGIC);
        st.extend_from_slice(&(bts.len() as u64).to_le_bytes());
        st.extend_from_slice(&bts);
        for x in f.data.iter().chain(&f.tower) {
            st.extend_from_slice(&x.to_le_bytes());
        }
        Ok((
            slf.get_type().getattr("_from_state")?,
            (pyo3::types::PyBytes::new(slf.py(), &st),),
        ))
    }

    /// Rebuild from pickle state (`.bts` bytes, optionally followed by the exact velocities).
    #[staticmethod]
    fn _from_state(state: &[u8]) -> PyResult<Self> {
        let bad = |m: &str| config_error(None, format!("pickle state of a BtsField: {m}"));
        let Some(rest) = state.strip_prefix(BTS_STATE_MAGIC) else {
            // An older pickle: the .bts bytes alone.
            return Ok(PyBtsField {
                inner: windtrain::wind::io::read_bts_bytes(state, "pickle").py_err()?,
            });
        };
        let (len, rest) = rest.split_at_checked(8).ok_or_else(|| bad("truncated"))?;
        let n = u64::from_le_bytes(len.try_into().map_err(|_| bad("truncated"))?);
        let n = usize::try_from(n).map_err(|_| bad("length"))?;
        let (bts, exact) = rest.split_at_checked(n).ok_or_else(|| bad("truncated"))?;
        let mut inner = windtrain::wind::io::read_bts_bytes(bts, "pickle").py_err()?;
        if exact.len() != 4 * (inner.data.len() + inner.tower.len()) {
            return Err(bad("velocity block does not fit the header"));
        }
        let values: Vec<f32> = exact
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        if values.iter().any(|v| !v.is_finite()) {
            return Err(bad("non-finite velocity"));
        }
        let (data, tower) = values.split_at(inner.data.len());
        inner.data = data.to_vec();
        inner.tower = tower.to_vec();
        Ok(PyBtsField { inner })
    }
}

/// Marks a `BtsField` pickle state that carries the exact velocities after the `.bts` bytes.
const BTS_STATE_MAGIC: &[u8; 4] = b"WTB1";

/// Read a TurbSim `.bts` file (any TurbSim or openfast-io writer).
#[pyfunction]
pub fn read_bts(py: Python<'_>, path: std::path::PathBuf) -> PyResult<PyBtsField> {
    let f = py.detach(|| windtrain::wind::read_bts(&path)).py_err()?;
    Ok(PyBtsField { inner: f })
}

/// Velocities at broadcast points from any inflow.
fn query<'py>(
    py: Python<'py>,
    field: &(dyn Inflow + Sync),
    y_m: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    z_m: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    t_s: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let b = np.call_method1(
        "broadcast_arrays",
        (y_m.as_untyped(), z_m.as_untyped(), t_s.as_untyped()),
    )?;
    let shape: Vec<usize> = b.get_item(0)?.getattr("shape")?.extract()?;
    let flat = |i: usize| -> PyResult<Vec<f64>> {
        let a = np.call_method1("ravel", (b.get_item(i)?,))?;
        let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = a.extract()?;
        Ok(a.as_array().iter().copied().collect())
    };
    let (ys, zs, ts) = (flat(0)?, flat(1)?, flat(2)?);
    // A NaN coordinate would be clamped to a grid corner and return a plausible velocity.
    for (name, v) in [("y_m", &ys), ("z_m", &zs), ("t_s", &ts)] {
        if let Some((k, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(config_error(
                Some(name),
                format!("{name} = {x} at point {k} is not a finite number"),
            ));
        }
    }
    let out: Vec<f64> = py.detach(|| {
        ys.iter()
            .zip(&zs)
            .zip(&ts)
            .flat_map(|((y, z), t)| field.velocity(*y, *z, *t))
            .collect()
    });
    let n = ys.len();
    let arr: Bound<'py, PyArray2<f64>> = numpy::ndarray::Array2::from_shape_vec((n, 3), out)
        .map_err(|e| SimulationError::new_err(e.to_string()))?
        .into_pyarray(py);
    let mut full = shape;
    full.push(3);
    Ok(arr.reshape(full)?.into_any())
}

/// Generate a turbulent wind field (paper eqs. 23-36) from `config` (a `WindConfig`, a dict of
/// overrides, or None for the paper's defaults).
#[pyfunction]
#[pyo3(signature = (config = None, *, n_threads = None, progress = false))]
pub fn generate_wind(
    py: Python<'_>,
    config: Option<&Bound<'_, PyAny>>,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<PyWindField> {
    let cfg = PyWindConfig::extract_arg(config, "config")?;
    let threads = runner::threads_arg(n_threads)?;
    let f = runner::run(py, "wind", threads, progress, |p| {
        windtrain::wind::generate(&cfg, p)
    })?
    .py_err()?;
    crate::warn::warn_user(py, &f.report().warnings)?;
    Ok(PyWindField::new(f))
}

/// Add this module's classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWindConfig>()?;
    m.add_class::<PyWindField>()?;
    m.add_class::<PyBtsField>()?;
    m.add_function(wrap_pyfunction!(read_bts, m)?)?;
    m.add_function(wrap_pyfunction!(generate_wind, m)?)?;
    Ok(())
}
