//! The observer of an integration (argmin's `Observe`): what both integrators hand out at t = 0
//! and at every output sample ([`Sample`]: the state, the mesh forces of paper eqs. 11-16 and
//! sl_i of eq. 39), the [`Recorder`] trait that receives it, and the two recorders the crate
//! ships ([`NoRecorder`], [`FullRecorder`]: every channel). Load sharing (eq. 40) is taken at
//! every step by the integrators themselves, not through the recorder.

use windtrain_core::ConfigError;

use crate::model::GearModel;

/// One output sample handed to a [`Recorder`].
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Time in s.
    pub time_s: f64,
    /// Displacement of every DOF (m, rad; see `Layout`).
    pub displacement: &'a [f64],
    /// Velocity of every DOF (m/s, rad/s).
    pub velocity: &'a [f64],
    /// Dynamic normal mesh force k (v.q - e) + c (v.q' - e') per half mesh (mesh-index order), N.
    pub mesh_force_n: &'a [f64],
    /// sl_i (eq. 39) per half mesh (mesh-index order); NaN for an unloaded set.
    pub sl: &'a [f64],
}

/// Observer of the integration (argmin's `Observe`): it sees the state at t = 0 and at every
/// output sample and keeps what its caller needs. Load sharing (eq. 40) does not go through it.
pub trait Recorder {
    /// Called once before the first sample with the number of samples to come.
    fn start(&mut self, model: &GearModel, samples: usize) {
        let _ = (model, samples);
    }
    /// One output sample.
    fn record(&mut self, model: &GearModel, sample: &Sample<'_>);
}

/// A recorder that keeps nothing (load sharing and the final state only).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoRecorder;

impl Recorder for NoRecorder {
    fn record(&mut self, _: &GearModel, _: &Sample<'_>) {}
}

/// Keeps every channel: displacements, mesh forces, sl_i(t), bearing and support forces.
#[derive(Debug, Clone, Default)]
pub struct FullRecorder {
    /// Sample times in s.
    pub time_s: Vec<f64>,
    /// Displacement of every DOF per sample, `[dof][sample]`, m or rad.
    pub displacement: Vec<Vec<f64>>,
    /// Mesh forces, `[mesh][sample]`, N.
    pub mesh_force_n: Vec<Vec<f64>>,
    /// sl_i(t) (eq. 39), `[mesh][sample]`.
    pub sl: Vec<Vec<f64>>,
    /// Bearing and support forces, `[bearing][sample]`, N (ring torsion N m).
    pub bearing_force_n: Vec<Vec<f64>>,
    /// The grounded supports' DOFs (the channels after the planet bearings).
    pub(crate) supports: Vec<usize>,
    /// Why the buffers could not be reserved (the allocator refused them), if so.
    pub(crate) refused: Option<ConfigError>,
}

/// `k` empty channels with room for `samples` values each, reserved with `try_reserve_exact`;
/// a refusal is an error naming the gear series and the fields that size it.
fn try_channels(k: usize, samples: usize) -> Result<Vec<Vec<f64>>, ConfigError> {
    (0..k)
        .map(|_| {
            windtrain_core::alloc::try_with_capacity(
                samples,
                "the gear time series",
                &["gear_solver.duration_s", "gear_solver.output_rate_hz"],
            )
        })
        .collect()
}

/// Grounded supports: every DOF with a diagonal stiffness.
fn grounded(model: &GearModel) -> Vec<usize> {
    (0..model.dofs())
        .filter(|&i| model.diag_k[i] > 0.0)
        .collect()
}

impl Recorder for FullRecorder {
    fn start(&mut self, model: &GearModel, samples: usize) {
        self.supports = grounded(model);
        let nb = model.bearing.len() + self.supports.len();
        let reserved = (|| -> Result<(), ConfigError> {
            self.time_s = try_channels(1, samples)?.pop().unwrap_or_default();
            self.displacement = try_channels(model.dofs(), samples)?;
            self.mesh_force_n = try_channels(model.meshes.len(), samples)?;
            self.sl = try_channels(model.meshes.len(), samples)?;
            self.bearing_force_n = try_channels(nb, samples)?;
            Ok(())
        })();
        self.refused = reserved.err();
    }

    fn record(&mut self, model: &GearModel, s: &Sample<'_>) {
        if self.refused.is_some() {
            return; // no buffers: `simulate` reports the refusal after the march
        }
        let (q, v) = (s.displacement, s.velocity);
        self.time_s.push(s.time_s);
        for (o, x) in self.displacement.iter_mut().zip(q) {
            o.push(*x);
        }
        for j in 0..s.mesh_force_n.len() {
            self.mesh_force_n[j].push(s.mesh_force_n[j]);
            self.sl[j].push(s.sl[j]);
        }
        for (o, &si) in self.bearing_force_n.iter_mut().zip(&model.bearing) {
            let sp = &model.springs[si];
            o.push(sp.k * (sp.project(q) - sp.offset) + sp.c * sp.project(v));
        }
        let nbear = model.bearing.len();
        for (o, &i) in self.bearing_force_n[nbear..].iter_mut().zip(&self.supports) {
            o.push(model.diag_k[i] * q[i] + model.diag_c[i] * v[i]);
        }
    }
}
