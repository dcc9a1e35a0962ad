//! Time integration: fixed-step RK4 on (q, q') with a sparse mesh-list right-hand side
//! (paper eq. 17 with the excitations of eqs. 21-22), output through a [`Recorder`] and load
//! sharing (eqs. 39-40) accumulated at every step.
//!
//! Three parts: the problem (`Rhs`: M q'' + C q' + K q = F(t), eq. 17), the method (`Rk4`: one
//! classical RK4 step, owning its stage buffers) and the driver ([`integrate`]: step choice,
//! initial state, divergence guard, output samples to a [`Recorder`], and the
//! [`LoadSharingAccumulator`] fed with the mesh forces of every step, so eq. 40 does not depend on
//! the output rate). [`simulate()`] is the driver with the [`FullRecorder`] (every channel).
//!
//! The right-hand side is M^-1 (F(t) minus, over the list of springs and half meshes with at most
//! 8 non-zeros each, v_j [k_j (v_j.q - e_j(t)) + c_j (v_j.q' - e_j'(t))], minus the diagonal
//! supports), never a dense matrix product. The step comes from the eigenvalues lambda of the
//! damped first-order system [[0, I], [-M^-1 K, -M^-1 C]]: h_limit is the smallest over lambda of
//! the largest h with |R(lambda h)| <= 1, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 (support damping
//! C = 0.002 s K puts eigenvalues far off the imaginary axis, so the undamped frequencies alone
//! would not do). When the Schur decomposition does not converge the limit falls back to a bound
//! that always answers: R_min / rho, rho = sqrt(|K~|_inf) + |C~|_inf >= |lambda| (Gershgorin on the
//! balanced first-order matrix) and R_min the radius of the largest left half-disc inside the RK4
//! stability region. The automatic step is
//! `step_margin` h_limit rounded down to divide the output interval. A user step is never checked
//! against the eigenvalues: it is refused only above 2 sqrt(2) / omega_d (omega_d^2 = max K_ii /
//! m_i, a Rayleigh quotient, so the fastest undamped mode is surely unstable there); between the
//! true limit and that bound the divergence guard stops the run with a smaller step to try.

#![allow(clippy::needless_range_loop)] // index loops mirror the RK4 formulas

use nalgebra::{DMatrix, Schur};
use serde::Serialize;
use windtrain_core::{ConfigError, Progress};

use crate::GearError;
use crate::config::GearSimConfig;
use crate::loadsharing::{
    GlobalLoadSharing, LoadSharingAccumulator, PerMeshSide, PlanetSharing, sl_sample,
};
use crate::model::{GearModel, harmonic_table};

/// Carrier input torque as a time series (linear interpolation, held constant beyond the ends).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct TorqueSeries {
    /// Sample times in s, strictly increasing.
    pub time_s: Vec<f64>,
    /// Carrier input torque in N m at each time.
    pub torque_n_m: Vec<f64>,
}

impl TorqueSeries {
    /// A constant torque in N m.
    pub fn constant(torque_n_m: f64) -> Self {
        TorqueSeries {
            time_s: vec![0.0],
            torque_n_m: vec![torque_n_m],
        }
    }

    /// Check lengths, finiteness and ordering.
    pub fn check(&self) -> Result<(), GearError> {
        if self.time_s.is_empty() || self.time_s.len() != self.torque_n_m.len() {
            return Err(GearError::Torque(format!(
                "need equal, non-zero numbers of times and torques (got {} and {})",
                self.time_s.len(),
                self.torque_n_m.len()
            )));
        }
        for (i, (t, q)) in self.time_s.iter().zip(&self.torque_n_m).enumerate() {
            if !t.is_finite() || !q.is_finite() {
                return Err(GearError::Torque(format!(
                    "sample {i} is not finite (t = {t} s, torque = {q} N m)"
                )));
            }
            if i > 0 && *t <= self.time_s[i - 1] {
                return Err(GearError::Torque(format!(
                    "times must increase strictly: time_s[{i}] = {t} <= time_s[{}] = {}",
                    i - 1,
                    self.time_s[i - 1]
                )));
            }
        }
        Ok(())
    }
}

/// Linear interpolation of a torque series with a moving cursor (times visited in increasing order).
pub(crate) struct TorqueCursor<'a> {
    pub(crate) s: &'a TorqueSeries,
    pub(crate) i: usize,
}

impl TorqueCursor<'_> {
    pub(crate) fn at(&mut self, t: f64) -> f64 {
        let ts = &self.s.time_s;
        let v = &self.s.torque_n_m;
        let n = ts.len();
        if n == 1 || t <= ts[0] {
            return v[0];
        }
        if t >= ts[n - 1] {
            return v[n - 1];
        }
        while self.i + 1 < n && ts[self.i + 1] < t {
            self.i += 1;
        }
        while self.i > 0 && ts[self.i] > t {
            self.i -= 1;
        }
        let (t0, t1) = (ts[self.i], ts[self.i + 1]);
        v[self.i] + (v[self.i + 1] - v[self.i]) * (t - t0) / (t1 - t0)
    }
}

/// Most output samples one run may keep (about 3.4 GB for the 44-DOF model).
pub const MAX_OUTPUT_SAMPLES: usize = 5_000_000;

/// Most RK4 steps one run may take (output samples x steps per sample): 1e9 steps are of the
/// order of an hour of integration; a smaller `step_s` than that allows is refused up front.
pub const MAX_RK4_STEPS: u64 = 1_000_000_000;

/// RK4 steps between cancellation checks inside an output interval (a step of the paper's model
/// is a few microseconds, so 4096 steps stay far below the 50 ms a Ctrl-C may wait).
const CANCEL_STRIDE: u64 = 4096;

/// RK4 stability limit of a model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepLimit {
    /// Largest stable RK4 step in s.
    pub limit_s: f64,
    /// Largest |lambda| of the damped first-order system in 1/s.
    pub max_abs_eigenvalue: f64,
    /// The eigenvalue that sets the limit (real, imaginary parts in 1/s); with the norm bound,
    /// (-rho, 0).
    pub critical_eigenvalue: (f64, f64),
    /// How the limit was found.
    pub method: LimitMethod,
}

/// How a [`StepLimit`] was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimitMethod {
    /// From the eigenvalues of the damped first-order system (Schur decomposition).
    Eigenvalues,
    /// The Schur decomposition did not converge: the conservative bound R_min / rho (module docs).
    NormBound,
}

fn rk4_amp(re: f64, im: f64) -> f64 {
    // |1 + z + z^2/2 + z^3/6 + z^4/24| by Horner in complex arithmetic.
    let (mut pr, mut pi) = (1.0 / 24.0, 0.0);
    for c in [1.0 / 6.0, 0.5, 1.0, 1.0] {
        let nr = pr * re - pi * im + c;
        let ni = pr * im + pi * re;
        pr = nr;
        pi = ni;
    }
    (pr * pr + pi * pi).sqrt()
}

/// Largest s with |R(s d)| <= 1 on [0, s] for the unit direction d = (dr, di), Re d <= 0.
fn rk4_radius(dr: f64, di: f64) -> f64 {
    let ds = 1e-3;
    let mut s = ds;
    while s < 4.0 {
        if rk4_amp(s * dr, s * di) > 1.0 {
            break;
        }
        s += ds;
    }
    let (mut lo, mut hi) = (s - ds, s);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if rk4_amp(mid * dr, mid * di) > 1.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

/// Compute the RK4 stability limit from the damped first-order eigenvalues.
pub fn stability_limit(model: &GearModel) -> Result<StepLimit, GearError> {
    let n = model.dofs();
    // With a stiffness wave the stiffest instant sets the limit (all meshes at their peak).
    let k = model.stiffness_matrix_scaled(model.peak_stiffness_factor());
    let mut c = model.damping_matrix();
    if model.gyro.is_some() {
        c += model.gyroscopic_matrix();
    }
    let isq: Vec<f64> = model.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -k[(i, j)] * isq[i] * isq[j];
            a[(n + i, n + j)] = -c[(i, j)] * isq[i] * isq[j];
        }
    }
    let rho = eigenvalue_bound(&a, n);
    // 10 000 QR sweeps: about 100 per eigenvalue pair, far above what a converging case needs
    // (a non-converging one used to spin through 1e6 before failing).
    let Some(schur) = Schur::try_new(a, 1e-14, 10_000) else {
        // Not converged (seen with K_s = K_p = 1e6, K_c = 1e10 N/m): the bound always answers.
        return Ok(StepLimit {
            limit_s: half_disc_radius() / rho,
            max_abs_eigenvalue: rho,
            critical_eigenvalue: (-rho, 0.0),
            method: LimitMethod::NormBound,
        });
    };
    let eig = schur.complex_eigenvalues();
    let amax = eig.iter().fold(0.0f64, |m, z| m.max(z.norm()));
    let mut best = (f64::INFINITY, (0.0, 0.0));
    for z in eig.iter() {
        let r = z.norm();
        if r <= 1e-7 * amax {
            continue; // the rigid-body pair (exactly zero in theory)
        }
        let mut re = z.re;
        if re > 1e-9 * amax {
            return Err(GearError::Unstable { re: z.re, im: z.im });
        }
        if re > 0.0 {
            re = 0.0;
        }
        let h = rk4_radius(re / r, z.im / r) / r;
        if h < best.0 {
            best = (h, (z.re, z.im));
        }
    }
    Ok(StepLimit {
        limit_s: best.0,
        max_abs_eigenvalue: amax,
        critical_eigenvalue: best.1,
        method: LimitMethod::Eigenvalues,
    })
}

/// Gershgorin bound on |lambda| of A = [[0, I], [-K~, -C~]] after the similarity D A D^-1 with
/// D = diag(I, I / w), w = sqrt(|K~|_inf): every row sum is then at most w + |C~|_inf, so
/// |lambda| <= sqrt(|K~|_inf) + |C~|_inf (unscaled, the bound would be |K~|, a square too big).
fn eigenvalue_bound(a: &DMatrix<f64>, n: usize) -> f64 {
    let row_sum = |i: usize, j0: usize| (j0..j0 + n).map(|j| a[(i, j)].abs()).sum::<f64>();
    let kn = (n..2 * n).map(|i| row_sum(i, 0)).fold(0.0f64, f64::max);
    let cn = (n..2 * n).map(|i| row_sum(i, n)).fold(0.0f64, f64::max);
    kn.sqrt() + cn
}

/// Radius of the largest half-disc {|z| <= R, Re z <= 0} inside the RK4 stability region: the
/// smallest boundary radius over the directions of the left half-plane (about 2.6).
fn half_disc_radius() -> f64 {
    (0..=90)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_2 * (1.0 + k as f64 / 90.0);
            rk4_radius(a.cos().min(0.0), a.sin())
        })
        .fold(f64::INFINITY, f64::min)
        * 0.99 // the sampled minimum between directions is within 1 %
}

/// 2 sqrt(2) / omega_d with omega_d^2 = max_i K_ii / m_i (peak mesh stiffness): above this step
/// the fastest undamped mode is unstable under RK4 (omega_max >= omega_d by the Rayleigh
/// quotient of the unit vectors). Diagonal only: always answers, costs nothing.
pub fn step_upper_bound(model: &GearModel) -> f64 {
    let mut kd = model.diag_k.clone();
    for s in &model.springs {
        for j in 0..s.len {
            kd[s.idx[j]] += s.k * s.coef[j] * s.coef[j];
        }
    }
    let peak = model.peak_stiffness_factor();
    for mesh in &model.meshes {
        let s = &mesh.spring;
        for j in 0..s.len {
            kd[s.idx[j]] += peak * s.k * s.coef[j] * s.coef[j];
        }
    }
    let w2 = kd
        .iter()
        .zip(&model.mass)
        .map(|(k, m)| k / m)
        .fold(0.0f64, f64::max);
    2.0 * std::f64::consts::SQRT_2 / w2.sqrt()
}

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
    supports: Vec<usize>,
    /// Why the buffers could not be reserved (the allocator refused them), if so.
    refused: Option<ConfigError>,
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

/// What every integration returns besides its recorder: load sharing over the window (every
/// step), the step used and the final state.
#[derive(Debug, Clone, Serialize)]
pub struct Integration {
    /// Eqs. 39-40 per mesh type and side over t >= transient_s, at every step; None when the
    /// window has no loaded sample (see [`GearError::NoLoad`]).
    pub load_sharing: Option<(GlobalLoadSharing, PlanetSharing)>,
    /// Mean carrier input torque over the window, N m.
    pub window_mean_torque_n_m: f64,
    /// Integration steps (states) in the load-sharing window.
    pub window_samples: usize,
    /// Steps of the window in which some mesh force was negative without `contact_loss` (a
    /// pulling contact: the load sharing is then invalid, see [`crate::loadsharing`]).
    pub tensile_samples: usize,
    /// Step used in s (RK4 or exact, see `integrator`).
    pub step_s: f64,
    /// RK4 stability limit in s (None when the user gave the step, or with the exact
    /// integrator, which has none).
    pub step_limit_s: Option<f64>,
    /// Number of steps taken.
    pub step_count: u64,
    /// The integrator that ran.
    pub integrator: crate::GearIntegrator,
    /// State q at the end (m, rad), to continue a run.
    pub final_displacement: Vec<f64>,
    /// State q' at the end (m/s, rad/s).
    pub final_velocity: Vec<f64>,
}

/// Result of a simulation: every channel sampled at the output rate, and load sharing.
#[derive(Debug, Clone, Serialize)]
pub struct GearRun {
    /// Sample times in s.
    pub time_s: Vec<f64>,
    /// DOF names (see `Layout::dof_names`).
    pub dof_names: Vec<String>,
    /// Displacement of every DOF per sample, `[dof][sample]`, m or rad.
    pub displacement: Vec<Vec<f64>>,
    /// Half-mesh names (mesh-index order, see `Layout::mesh_names`).
    pub mesh_names: Vec<String>,
    /// Dynamic normal mesh force k (v.q - e) + c (v.q' - e'), `[mesh][sample]`, N.
    pub mesh_force_n: Vec<Vec<f64>>,
    /// Time-varying load-sharing coefficient sl_i(t) (eq. 39), `[mesh][sample]`; NaN if unloaded.
    pub sl: Vec<Vec<f64>>,
    /// Bearing force names: planet bearings `planet{n}_{L|R}_{radial|tangential|axial}`, then the
    /// grounded supports `support_{dof name}` (sun, ring and carrier x, y, z; ring torsion).
    pub bearing_names: Vec<String>,
    /// Bearing and support spring forces k d + c d' (what the member exerts on its support or the
    /// planet on the carrier, positive along the DOF), `[bearing][sample]`, N (ring torsion: N m).
    pub bearing_force_n: Vec<Vec<f64>>,
    /// Eq. 40 with its window statistics per mesh type and side, over t >= transient_s at every
    /// integration step.
    pub load_sharing: GlobalLoadSharing,
    /// Whole-planet sharing, helix split and K_gamma over the same steps.
    pub planet_sharing: PlanetSharing,
    /// Global load sharing SL (eq. 40), `load_sharing` reduced to `global_sl`.
    pub global: PerMeshSide<f64>,
    /// max - min of sl_i over the window and planets (`load_sharing` reduced to `peak_to_peak`).
    pub peak_to_peak: PerMeshSide<f64>,
    /// Integration steps in the load-sharing window.
    pub window_samples: usize,
    /// Steps of the window with an unloaded mesh set (sl undefined, excluded), over all sets.
    pub unloaded_samples: usize,
    /// Steps of the window in which some mesh force was negative without `contact_loss`.
    pub tensile_samples: usize,
    /// False when `tensile_samples > 0`: the SL values of `global`, `load_sharing` and
    /// `planet_sharing` are then NaN (the maxima as computed are in `computed_sl`).
    pub valid: bool,
    /// Step used in s (RK4 or exact, see `integrator`).
    pub step_s: f64,
    /// RK4 stability limit in s (None when the user gave the step, or with the exact
    /// integrator).
    pub step_limit_s: Option<f64>,
    /// Number of steps taken.
    pub step_count: u64,
    /// The integrator that ran.
    pub integrator: crate::GearIntegrator,
    /// State q at the end (m, rad), to continue a run.
    pub final_displacement: Vec<f64>,
    /// State q' at the end (m/s, rad/s).
    pub final_velocity: Vec<f64>,
}

impl Integration {
    /// The load sharing, or the [`GearError::NoLoad`] that says why there is none.
    pub fn load_sharing(
        &self,
        model: &GearModel,
        sim: &GearSimConfig,
    ) -> Result<(GlobalLoadSharing, PlanetSharing), GearError> {
        self.load_sharing.clone().ok_or_else(|| GearError::NoLoad {
            window_start_s: sim.transient_s,
            window_end_s: sim.duration_s,
            mean_torque_n_m: self.window_mean_torque_n_m,
            nominal_torque_n_m: model.config.nominal_carrier_torque_n_m(),
        })
    }
}

/// The problem: the sparse right-hand side q'' = M^-1 (F(t) - C q' - K q) of eq. 17, with its
/// scratch buffers. Every evaluation leaves the mesh forces of its state in `force`.
struct Rhs<'a> {
    m: &'a GearModel,
    /// Mesh forces of the last evaluation (mesh-index order), N.
    force: Vec<f64>,
    minv: Vec<f64>,
    cs: Vec<(f64, f64)>,
    /// No stiffness wave and no contact loss: the plain linear force.
    linear: bool,
    /// Generator reference torque at the sun shaft (drivetrain), N m; None = T(t) / i.
    t_gen: Option<f64>,
    /// The springs (at most 4 entries each), padded to exactly 4 with zero coefficients.
    short: Vec<Short>,
    /// The half meshes as two contiguous 4-DOF blocks each.
    blocks: Vec<Block>,
    /// Scratch for the gyroscopic terms (empty when off).
    gp: Vec<f64>,
    gv: Vec<f64>,
}

/// A half mesh as two contiguous blocks of 4 DOFs (x, y, z, theta of a central half; xi, eta, z,
/// theta of the planet half).
struct Block {
    a: usize,
    b: usize,
    ca: [f64; 4],
    cb: [f64; 4],
    k: f64,
    c: f64,
    /// Tooth-thickness advance along the line of action, m (the deflection gains it).
    off: f64,
}

fn blocks(m: &GearModel) -> Vec<Block> {
    m.meshes
        .iter()
        .zip(&m.errors.thickness_m)
        .map(|(mesh, &off)| {
            let s = &mesh.spring;
            debug_assert!(
                s.len == 8
                    && (0..4).all(|j| s.idx[j] == s.idx[0] + j && s.idx[4 + j] == s.idx[4] + j)
            );
            let mut ca = [0.0; 4];
            let mut cb = [0.0; 4];
            ca.copy_from_slice(&s.coef[..4]);
            cb.copy_from_slice(&s.coef[4..]);
            Block {
                a: s.idx[0],
                b: s.idx[4],
                ca,
                cb,
                k: s.k,
                c: s.c,
                off,
            }
        })
        .collect()
}

/// A spring of at most 4 entries, padded (fixed-length loops).
struct Short {
    idx: [usize; 4],
    coef: [f64; 4],
    k: f64,
    c: f64,
    offset: f64,
}

fn shorten(m: &GearModel) -> Vec<Short> {
    m.springs
        .iter()
        .map(|s| {
            debug_assert!(s.len <= 4, "non-mesh springs have at most 4 entries");
            let mut idx = [s.idx[0]; 4];
            let mut coef = [0.0; 4];
            let n = s.len.min(4);
            idx[..n].copy_from_slice(&s.idx[..n]);
            coef[..n].copy_from_slice(&s.coef[..n]);
            Short {
                idx,
                coef,
                k: s.k,
                c: s.c,
                offset: s.offset,
            }
        })
        .collect()
}

impl<'a> Rhs<'a> {
    fn new(m: &'a GearModel, torque: &TorqueSeries) -> Self {
        Rhs {
            m,
            force: vec![0.0; m.meshes.len()],
            minv: m.mass.iter().map(|x| 1.0 / x).collect(),
            cs: vec![(0.0, 0.0); m.harmonics()],
            linear: m.peak_stiffness_factor() == 1.0 && !m.config.contact_loss,
            short: shorten(m),
            blocks: blocks(m),
            gp: vec![0.0; if m.gyro.is_some() { m.dofs() } else { 0 }],
            gv: vec![0.0; if m.gyro.is_some() { m.dofs() } else { 0 }],
            t_gen: if m.layout.drivetrain {
                Some(
                    m.config
                        .generator_torque_n_m
                        .unwrap_or(series_mean(torque) / m.geometry.ratio),
                )
            } else {
                None
            },
        }
    }

    #[inline]
    /// eq. 17: a = M^-1 (F(t) - C v - K q), with the mesh terms of eqs. 11-16 and the
    /// excitation e(t) of eqs. 21-22.
    fn accel(&mut self, t: f64, torque: f64, q: &[f64], v: &[f64], a: &mut [f64]) {
        let m = self.m;
        for i in 0..a.len() {
            a[i] = -(m.diag_k[i] * q[i] + m.diag_c[i] * v[i]);
        }
        let t_out = match self.t_gen {
            Some(tg) => tg,
            None => torque / m.geometry.ratio,
        };
        m.add_load(torque, t_out, a);
        for s in &self.short {
            let mut d = -s.offset;
            let mut dd = 0.0;
            for j in 0..4 {
                d += s.coef[j] * q[s.idx[j]];
                dd += s.coef[j] * v[s.idx[j]];
            }
            let f = s.k * d + s.c * dd;
            for j in 0..4 {
                a[s.idx[j]] -= f * s.coef[j];
            }
        }
        harmonic_table(m.mesh_frequency_rad_s, t, &mut self.cs);
        let cycles = m.mesh_frequency_rad_s * t / (2.0 * std::f64::consts::PI);
        let runout = m.errors.runout;
        let ce = if runout {
            m.errors.table(t)
        } else {
            [(0.0, 0.0); 3]
        };
        for (jm, b) in self.blocks.iter().enumerate() {
            let (mut e, mut de) = m.te(jm, &self.cs);
            if runout {
                let (u, du) = m.errors.runout_at(jm, &ce);
                e += u;
                de += du;
            }
            // Two contiguous 4-DOF blocks: the sun or ring half, and the planet half.
            let (qa, qb) = (&q[b.a..b.a + 4], &q[b.b..b.b + 4]);
            let (va, vb) = (&v[b.a..b.a + 4], &v[b.b..b.b + 4]);
            let mut d = b.off - e;
            let mut dd = -de;
            for j in 0..4 {
                d += b.ca[j] * qa[j] + b.cb[j] * qb[j];
                dd += b.ca[j] * va[j] + b.cb[j] * vb[j];
            }
            let f = if self.linear {
                b.k * d + b.c * dd
            } else {
                m.mesh_force_law(jm, d, dd, cycles)
            };
            self.force[jm] = f;
            let aa = &mut a[b.a..b.a + 4];
            for j in 0..4 {
                aa[j] -= f * b.ca[j];
            }
            let ab = &mut a[b.b..b.b + 4];
            for j in 0..4 {
                ab[j] -= f * b.cb[j];
            }
        }
        if let Some(gy) = &m.gyro {
            gy.add_forces(&m.rigid_mode, q, v, &mut self.gp, &mut self.gv, a);
        }
        for i in 0..a.len() {
            a[i] *= self.minv[i];
        }
    }

    fn mesh_forces(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        let m = self.m;
        harmonic_table(m.mesh_frequency_rad_s, t, &mut self.cs);
        let cycles = m.mesh_frequency_rad_s * t / (2.0 * std::f64::consts::PI);
        let ce = m.errors.table(t);
        for (jm, mesh) in m.meshes.iter().enumerate() {
            let s = &mesh.spring;
            let (mut e, mut de) = m.te(jm, &self.cs);
            if m.errors.runout {
                let (u, du) = m.errors.runout_at(jm, &ce);
                e += u;
                de += du;
            }
            let d = m.errors.thickness_m[jm] + s.project(q) - e;
            out[jm] = m.mesh_force_law(jm, d, s.project(v) - de, cycles);
        }
    }
}

/// The method: one classical RK4 step of (q, q') with its stage buffers. After [`Rk4::step`],
/// `start_force` holds the mesh forces of the state the step started from.
struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    qt: Vec<f64>,
    vt: Vec<f64>,
    v2: Vec<f64>,
    v3: Vec<f64>,
    start_force: Vec<f64>,
}

impl Rk4 {
    fn new(n: usize, meshes: usize) -> Self {
        let z = || vec![0.0; n];
        Rk4 {
            k1: z(),
            k2: z(),
            k3: z(),
            k4: z(),
            qt: z(),
            vt: z(),
            v2: z(),
            v3: z(),
            start_force: vec![0.0; meshes],
        }
    }

    /// Advance (q, v) from t to t + h; `tq` holds the torque at t, t + h/2 and t + h.
    #[inline]
    fn step(&mut self, rhs: &mut Rhs, t: f64, h: f64, tq: [f64; 3], q: &mut [f64], v: &mut [f64]) {
        let n = q.len();
        let Rk4 {
            k1,
            k2,
            k3,
            k4,
            qt,
            vt,
            v2,
            v3,
            start_force,
        } = self;
        rhs.accel(t, tq[0], q, v, k1);
        start_force.copy_from_slice(&rhs.force);
        for i in 0..n {
            qt[i] = q[i] + 0.5 * h * v[i];
            vt[i] = v[i] + 0.5 * h * k1[i];
        }
        v2.copy_from_slice(vt);
        rhs.accel(t + 0.5 * h, tq[1], qt, vt, k2);
        for i in 0..n {
            qt[i] = q[i] + 0.5 * h * v2[i];
            vt[i] = v[i] + 0.5 * h * k2[i];
        }
        v3.copy_from_slice(vt);
        rhs.accel(t + 0.5 * h, tq[1], qt, vt, k3);
        for i in 0..n {
            qt[i] = q[i] + h * v3[i];
            vt[i] = v[i] + h * k3[i];
        }
        rhs.accel(t + h, tq[2], qt, vt, k4);
        for i in 0..n {
            q[i] += h / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + vt[i]);
            v[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}
/// Time average of the series over its span (the single value for a constant).
pub(crate) fn series_mean(s: &TorqueSeries) -> f64 {
    let n = s.time_s.len();
    if n == 1 {
        return s.torque_n_m[0];
    }
    let mut acc = 0.0;
    for i in 1..n {
        acc += 0.5 * (s.torque_n_m[i] + s.torque_n_m[i - 1]) * (s.time_s[i] - s.time_s[i - 1]);
    }
    acc / (s.time_s[n - 1] - s.time_s[0])
}

/// x -= r (r^T M x) / (r^T M r): remove the rigid-body component.
pub(crate) fn remove_rigid(r: &[f64], m: &[f64], x: &mut [f64], rmr: f64) {
    let a: f64 = r
        .iter()
        .zip(m)
        .zip(x.iter())
        .map(|((r, m), x)| r * m * x)
        .sum::<f64>()
        / rmr;
    for (xi, ri) in x.iter_mut().zip(r) {
        *xi -= a * ri;
    }
}

/// Simulate the gearbox under a carrier torque series, starting from the static equilibrium at
/// t = 0 (torque and transmission errors at t = 0) at rest, keeping every channel.
pub fn simulate(
    model: &GearModel,
    torque: &TorqueSeries,
    sim: &GearSimConfig,
    progress: &Progress,
) -> Result<GearRun, GearError> {
    simulate_from(model, torque, sim, progress, None)
}

/// As [`simulate`], optionally from a given initial state (q, q') in m, rad and m/s, rad/s.
/// A window without net positive load is an error ([`GearError::NoLoad`]); use [`integrate`]
/// for load-free dynamics.
pub fn simulate_from(
    model: &GearModel,
    torque: &TorqueSeries,
    sim: &GearSimConfig,
    progress: &Progress,
    initial: Option<(&[f64], &[f64])>,
) -> Result<GearRun, GearError> {
    let mut rec = FullRecorder::default();
    let it = integrate(model, torque, sim, progress, initial, &mut rec)?;
    if let Some(e) = rec.refused.take() {
        return Err(GearError::Config(e));
    }
    let (load_sharing, planet_sharing) = it.load_sharing(model, sim)?;
    let lay = &model.layout;
    let dof_names = lay.dof_names();
    let mut bearing_names = Vec::with_capacity(rec.bearing_force_n.len());
    for p in 0..lay.planets {
        for s in ["L", "R"] {
            for c in ["radial", "tangential", "axial"] {
                bearing_names.push(format!("planet{}_{s}_{c}", p + 1));
            }
        }
    }
    for &i in &rec.supports {
        bearing_names.push(format!("support_{}", dof_names[i]));
    }
    Ok(GearRun {
        time_s: rec.time_s,
        dof_names,
        displacement: rec.displacement,
        mesh_names: lay.mesh_names(),
        mesh_force_n: rec.mesh_force_n,
        sl: rec.sl,
        bearing_names,
        bearing_force_n: rec.bearing_force_n,
        global: load_sharing.map(|w| w.global_sl),
        peak_to_peak: load_sharing.map(|w| w.peak_to_peak),
        unloaded_samples: load_sharing
            .iter()
            .map(|(_, _, w)| w.unloaded_samples)
            .sum(),
        load_sharing,
        planet_sharing,
        window_samples: it.window_samples,
        tensile_samples: it.tensile_samples,
        valid: it.tensile_samples == 0,
        step_s: it.step_s,
        step_limit_s: it.step_limit_s,
        step_count: it.step_count,
        integrator: it.integrator,
        final_displacement: it.final_displacement,
        final_velocity: it.final_velocity,
    })
}

/// Below this fraction of the nominal carrier torque a load-sharing window is refused: eq. 39
/// divides by the total mesh force, and there the ratio measures the excitation, not sharing.
pub const MIN_LOAD_FRACTION: f64 = 1e-3;

/// The load sharing of a closed window and its mean carrier torque, N m: the statistics only
/// when the mean torque `torque_sum / torque_n` exceeds [`MIN_LOAD_FRACTION`] of the nominal
/// (shared by the RK4 and the exact integrators).
pub(crate) fn close_window(
    model: &GearModel,
    ls: &LoadSharingAccumulator,
    torque_sum: f64,
    torque_n: usize,
) -> (Option<(GlobalLoadSharing, PlanetSharing)>, f64) {
    let mean_torque = torque_sum / torque_n.max(1) as f64;
    let nominal = model.config.nominal_carrier_torque_n_m();
    let load_sharing = if mean_torque > MIN_LOAD_FRACTION * nominal {
        ls.finish()
    } else {
        None
    };
    (load_sharing, mean_torque)
}

/// The step: (h, steps per output interval, output samples, stability limit if computed).
fn choose_step(
    model: &GearModel,
    sim: &GearSimConfig,
) -> Result<(f64, u64, usize, Option<StepLimit>), GearError> {
    let dt_out = 1.0 / sim.output_rate_hz;
    let (target, limit) = match sim.step_s {
        Some(h) => (h, None),
        None => {
            let l = stability_limit(model)?;
            (sim.step_margin * l.limit_s, Some(l))
        }
    };
    let per_out = ((dt_out / target) * (1.0 - 1e-12)).ceil().max(1.0) as u64;
    let h = dt_out / per_out as f64;
    if let Some(requested) = sim.step_s {
        let bound = step_upper_bound(model);
        if h > bound {
            return Err(GearError::StepAboveLimit {
                step_s: requested,
                limit_s: bound,
            });
        }
    }
    let n_out = (sim.duration_s * sim.output_rate_hz).round().max(1.0) as usize;
    if n_out > MAX_OUTPUT_SAMPLES {
        return Err(GearError::Config(
            windtrain_core::ConfigError::inconsistent(
                &["gear_solver.duration_s", "gear_solver.output_rate_hz"],
                format!(
                    "{n_out} output samples exceed the limit of {MAX_OUTPUT_SAMPLES} (memory); lower output_rate_hz or split the run"
                ),
            ),
        ));
    }
    let steps = per_out.saturating_mul(n_out as u64);
    if steps > MAX_RK4_STEPS {
        return Err(GearError::Config(
            windtrain_core::ConfigError::inconsistent(
                &["gear_solver.duration_s", "gear_solver.step_s"],
                format!(
                    "{steps} RK4 steps (step {h:.3e} s over {} s) exceed the limit of {MAX_RK4_STEPS}; use a larger step_s or a shorter duration_s",
                    sim.duration_s
                ),
            ),
        ));
    }
    Ok((h, per_out, n_out, limit))
}

/// Every torque of the series within the one bound of the gearbox
/// ([`crate::GearboxConfig::torque_bound_n_m`]); a constant names `torque_n_m`, a series its
/// sample.
fn check_torque_bound(model: &GearModel, torque: &TorqueSeries) -> Result<(), GearError> {
    let c = &model.config;
    if torque.torque_n_m.len() == 1 {
        return Ok(c.check_torque("torque_n_m", torque.torque_n_m[0])?);
    }
    for (i, (&t, &q)) in torque.time_s.iter().zip(&torque.torque_n_m).enumerate() {
        c.check_torque(&format!("torque series sample {i} (t = {t} s)"), q)?;
    }
    Ok(())
}

/// The initial state: given, or the static equilibrium at t = 0 at rest.
pub(crate) fn initial_state(
    model: &GearModel,
    torque0: f64,
    initial: Option<(&[f64], &[f64])>,
) -> Result<(Vec<f64>, Vec<f64>), GearError> {
    let n = model.dofs();
    match initial {
        Some((q0, v0)) => {
            if q0.len() != n || v0.len() != n {
                return Err(GearError::Numerical(format!(
                    "initial state must have {n} entries"
                )));
            }
            Ok((q0.to_vec(), v0.to_vec()))
        }
        None => {
            let nm = model.meshes.len();
            let (mut u0, mut du0) = (vec![0.0; nm], vec![0.0; nm]);
            model.mesh_excitation(0.0, true, &mut u0, &mut du0);
            Ok((model.solve_static(torque0, &u0)?, vec![0.0; n]))
        }
    }
}

/// Divergence bound: 1000 times the static displacement scale under the largest torque.
fn divergence_bound(
    model: &GearModel,
    torque: &TorqueSeries,
    q0: &[f64],
) -> Result<f64, GearError> {
    let te_scale = model
        .meshes
        .iter()
        .map(|m| m.te.iter().map(|(a, b)| a.abs() + b.abs()).sum::<f64>())
        .fold(0.0, f64::max)
        + model.errors.scale_m();
    let t_abs = torque.torque_n_m.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let q_t = model.solve_static(t_abs, &vec![0.0; model.meshes.len()])?;
    let q_scale = q0
        .iter()
        .chain(q_t.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    Ok(1e3 * (q_scale + 10.0 * te_scale + 1e-6))
}

/// The driver: integrate from t = 0 to `sim.duration_s`, hand the state at t = 0 and at every
/// output sample to `recorder`, and accumulate load sharing (eqs. 39-40, whole planet, K_gamma)
/// from the mesh forces of every step with t >= `sim.transient_s`.
pub fn integrate<R: Recorder>(
    model: &GearModel,
    torque: &TorqueSeries,
    sim: &GearSimConfig,
    progress: &Progress,
    initial: Option<(&[f64], &[f64])>,
    recorder: &mut R,
) -> Result<Integration, GearError> {
    use windtrain_core::Validate;
    sim.validate()?;
    torque.check()?;
    check_torque_bound(model, torque)?;
    let exact = match sim.integrator {
        crate::GearIntegrator::Exact => true,
        crate::GearIntegrator::Auto => crate::discrete::exact_unsupported(model).is_none(),
        crate::GearIntegrator::Rk4 => false,
    };
    if exact {
        return crate::discrete::integrate_exact(model, torque, sim, progress, initial, recorder);
    }
    let n = model.dofs();
    let nm = model.meshes.len();
    let (h, per_out, n_out, limit) = choose_step(model, sim)?;
    let dt_out = 1.0 / sim.output_rate_hz;
    progress.add_total(n_out as u64);

    let mut cursor = TorqueCursor { s: torque, i: 0 };
    let mut rhs = Rhs::new(model, torque);
    let (mut q, mut v) = initial_state(model, cursor.at(0.0), initial)?;
    let bound = divergence_bound(model, torque, &q)?;
    let rmr: f64 = model
        .rigid_mode
        .iter()
        .zip(&model.mass)
        .map(|(r, m)| r * r * m)
        .sum();
    remove_rigid(&model.rigid_mode, &model.mass, &mut q, rmr);
    remove_rigid(&model.rigid_mode, &model.mass, &mut v, rmr);

    let mut fbuf = vec![0.0; nm];
    let mut slbuf = vec![0.0; nm];
    let mut record = |t: f64, q: &[f64], v: &[f64], rhs: &mut Rhs, rec: &mut R| {
        rhs.mesh_forces(t, q, v, &mut fbuf);
        sl_sample(&model.layout, &fbuf, &mut slbuf);
        rec.record(
            model,
            &Sample {
                time_s: t,
                displacement: q,
                velocity: v,
                mesh_force_n: &fbuf,
                sl: &slbuf,
            },
        );
    };
    recorder.start(model, n_out + 1);
    record(0.0, &q, &v, &mut rhs, recorder);

    let t_window = sim.transient_s - 1e-12 * dt_out;
    let mut ls =
        LoadSharingAccumulator::with_options(&model.layout, !model.config.contact_loss, false);
    let (mut torque_sum, mut torque_n) = (0.0, 0usize);
    let mut rk = Rk4::new(n, nm);
    let mut step: u64 = 0;
    for o in 0..n_out {
        for _ in 0..per_out {
            let t = step as f64 * h;
            let tq = [cursor.at(t), cursor.at(t + 0.5 * h), cursor.at(t + h)];
            rk.step(&mut rhs, t, h, tq, &mut q, &mut v);
            if t >= t_window {
                // Eqs. 39-40 at every step: the state this step started from.
                ls.add(t, &rk.start_force);
                torque_sum += tq[0];
                torque_n += 1;
            }
            step += 1;
            if step.is_multiple_of(CANCEL_STRIDE) {
                progress.check()?;
            }
        }
        // Remove the rigid-body component that round-off feeds (boundary condition (a) leaves the
        // rotation free; r.F = 0 and C r = 0 hold only to rounding).
        // With the drivetrain the rigid rotation is physical but its angle is a gauge (no force
        // depends on it): remove the angle only and keep the speed deviation.
        remove_rigid(&model.rigid_mode, &model.mass, &mut q, rmr);
        if !model.layout.drivetrain {
            remove_rigid(&model.rigid_mode, &model.mass, &mut v, rmr);
        }
        let t = (o + 1) as f64 * dt_out;
        let qm = q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !qm.is_finite() || v.iter().any(|x| !x.is_finite()) || qm > bound {
            let auto = limit
                .map(|l| sim.step_margin * l.limit_s)
                .unwrap_or(f64::INFINITY);
            return Err(GearError::Diverged {
                time_s: t,
                step_s: h,
                suggested_step_s: (0.5 * h).min(auto),
                reason: if qm.is_finite() {
                    format!("displacement {qm:.3e} exceeds 1000 times the static scale")
                } else {
                    "non-finite state".into()
                },
            });
        }
        record(t, &q, &v, &mut rhs, recorder);
        progress.advance(1);
        progress.check()?;
    }
    // The final state closes the window.
    let t_end = step as f64 * h;
    if t_end >= t_window {
        rhs.mesh_forces(t_end, &q, &v, &mut rk.start_force);
        ls.add(t_end, &rk.start_force);
        torque_sum += cursor.at(t_end);
        torque_n += 1;
    }
    let (load_sharing, mean_torque) = close_window(model, &ls, torque_sum, torque_n);
    Ok(Integration {
        load_sharing,
        window_mean_torque_n_m: mean_torque,
        window_samples: ls.samples(),
        tensile_samples: ls.tensile_samples(),
        step_s: h,
        step_limit_s: limit.map(|l| l.limit_s),
        step_count: step,
        integrator: crate::GearIntegrator::Rk4,
        final_displacement: q,
        final_velocity: v,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sparse_rhs_equals_dense_matrices() {
        let m = GearModel::new(&crate::GearboxConfig::default()).unwrap();
        let n = m.dofs();
        let q: Vec<f64> = (0..n)
            .map(|i| 1e-6 * ((i * 7919) % 13) as f64 - 6e-6)
            .collect();
        let v: Vec<f64> = (0..n)
            .map(|i| 1e-4 * ((i * 104729) % 11) as f64 - 5e-4)
            .collect();
        let t = 0.0123;
        let mut rhs = Rhs::new(&m, &TorqueSeries::constant(1e6));
        let mut a = vec![0.0; n];
        rhs.accel(t, 1e6, &q, &v, &mut a);
        let k = m.stiffness_matrix();
        let c = m.damping_matrix();
        let mut f = vec![0.0; n];
        m.load_vector(1e6, &mut f);
        let mut cs = vec![(0.0, 0.0); m.harmonics()];
        harmonic_table(m.mesh_frequency_rad_s, t, &mut cs);
        for (j, mesh) in m.meshes.iter().enumerate() {
            let (e, de) = m.te(j, &cs);
            for jj in 0..mesh.spring.len {
                f[mesh.spring.idx[jj]] +=
                    (mesh.spring.k * e + mesh.spring.c * de) * mesh.spring.coef[jj];
            }
        }
        let qv = nalgebra::DVector::from_vec(q.clone());
        let vv = nalgebra::DVector::from_vec(v.clone());
        let kq = &k * &qv;
        let cv = &c * &vv;
        for i in 0..n {
            let dense = (f[i] - kq[i] - cv[i]) / m.mass[i];
            let scale = (kq[i].abs() + cv[i].abs() + f[i].abs()) / m.mass[i] + 1e-30;
            assert!(
                (a[i] - dense).abs() < 1e-12 * scale,
                "dof {i}: {} vs {dense}",
                a[i]
            );
        }
    }

    #[test]
    fn sparse_rhs_with_every_option_equals_the_dense_model() {
        // Error sources, tie and gyroscopic terms on: the sparse right-hand side must equal
        // M^-1 (F + F_exc(t) - K q - (C + G) q') with the dense matrices and the public
        // excitation force (the one another integrator would use).
        let cfg = crate::GearboxConfig {
            tolerance_grade: Some(6),
            carrier_eccentricity_m: Some(7e-6),
            carrier_eccentricity_phase_rad: 0.3,
            planet_eccentricity_phase_rad: vec![0.2, 0.0, 1.0],
            herringbone_tie_n_per_m: Some(1e10),
            gyroscopic: true,
            ..Default::default()
        };
        let m = GearModel::new(&cfg).unwrap();
        let n = m.dofs();
        let q: Vec<f64> = (0..n)
            .map(|i| 1e-6 * ((i * 7919) % 13) as f64 - 6e-6)
            .collect();
        let v: Vec<f64> = (0..n)
            .map(|i| 1e-4 * ((i * 104729) % 11) as f64 - 5e-4)
            .collect();
        let t = 0.0123;
        let mut rhs = Rhs::new(&m, &TorqueSeries::constant(1e6));
        let mut a = vec![0.0; n];
        rhs.accel(t, 1e6, &q, &v, &mut a);
        let k = m.stiffness_matrix();
        let c = m.damping_matrix() + m.gyroscopic_matrix();
        let mut f = vec![0.0; n];
        m.load_vector(1e6, &mut f);
        let mut fe = vec![0.0; n];
        m.excitation_force(t, &mut fe);
        let kq = &k * nalgebra::DVector::from_vec(q.clone());
        let cv = &c * nalgebra::DVector::from_vec(v.clone());
        for i in 0..n {
            let dense = (f[i] + fe[i] - kq[i] - cv[i]) / m.mass[i];
            let scale = (kq[i].abs() + cv[i].abs() + f[i].abs() + fe[i].abs()) / m.mass[i] + 1e-30;
            assert!(
                (a[i] - dense).abs() < 1e-11 * scale,
                "dof {i}: {} vs {dense}",
                a[i]
            );
        }
        // Coriolis sign (m x'' = F + 2 m Omega y' in a frame turning at +Omega): the force on the
        // carrier x from a carrier y velocity is +2 m Omega y', so G[x, y] = -2 m Omega.
        let ic = m.layout.carrier();
        let g = m.gyroscopic_matrix();
        let want = -2.0 * cfg.carrier_mass_kg * cfg.carrier_speed_rad_s();
        assert!((g[(ic, ic + 1)] - want).abs() < 1e-12 * want.abs());
        assert!((g[(ic + 1, ic)] + want).abs() < 1e-12 * want.abs());
    }

    #[test]
    fn rk4_limits_match_the_stability_polynomial() {
        // Imaginary axis: 2 sqrt(2); negative real axis: 2.7853 (reference/gear.md 4.1).
        assert!((rk4_radius(0.0, 1.0) - 2.0 * 2f64.sqrt()).abs() < 1e-9);
        assert!((rk4_radius(-1.0, 0.0) - 2.785).abs() < 1e-3);
    }

    #[test]
    fn step_above_limit_is_refused_and_divergence_is_caught() {
        let m = GearModel::new(&crate::GearboxConfig::default()).unwrap();
        let lim = stability_limit(&m).unwrap().limit_s;
        let bound = step_upper_bound(&m);
        // The Rayleigh bound is an upper bound of the true (damped) limit.
        assert!(bound > lim, "{bound} {lim}");
        let torque = TorqueSeries::constant(1e6);
        let sim = |h: f64| GearSimConfig {
            duration_s: 0.2,
            transient_s: 0.1,
            output_rate_hz: 1.0 / h,
            step_s: Some(h),
            integrator: crate::GearIntegrator::Rk4, // RK4's limit (auto would run exact)
            ..Default::default()
        };
        let e = simulate(&m, &torque, &sim(1.01 * bound), &Progress::new()).unwrap_err();
        assert!(matches!(e, GearError::StepAboveLimit { .. }), "{e}");
        assert!(e.to_string().contains(&format!("{bound:.4e}")), "{e}");
        // A user step between the limit and the bound is not refused: it must diverge and stop
        // with a smaller step to try.
        let h = (1.2 * lim).min(0.99 * bound);
        match simulate(&m, &torque, &sim(h), &Progress::new()).unwrap_err() {
            GearError::Diverged {
                suggested_step_s, ..
            } => {
                assert!(suggested_step_s < lim, "{suggested_step_s} {lim}")
            }
            other => panic!("expected divergence, got {other}"),
        }
    }

    #[test]
    fn norm_bound_is_below_the_eigenvalue_limit() {
        // The fallback must be conservative wherever both answer.
        let m = GearModel::new(&crate::GearboxConfig::default()).unwrap();
        let lim = stability_limit(&m).unwrap();
        assert_eq!(lim.method, LimitMethod::Eigenvalues);
        let n = m.dofs();
        let k = m.stiffness_matrix();
        let c = m.damping_matrix();
        let (mut kn, mut cn): (f64, f64) = (0.0, 0.0);
        for i in 0..n {
            let isq = |j: usize| 1.0 / (m.mass[i] * m.mass[j]).sqrt();
            kn = kn.max((0..n).map(|j| k[(i, j)].abs() * isq(j)).sum());
            cn = cn.max((0..n).map(|j| c[(i, j)].abs() * isq(j)).sum());
        }
        let rho = kn.sqrt() + cn;
        eprintln!(
            "|lambda|max {:.4e}, bound {rho:.4e}",
            lim.max_abs_eigenvalue
        );
        assert!(rho >= lim.max_abs_eigenvalue);
        assert!(half_disc_radius() / rho < lim.limit_s);
        // The half-disc radius: below the real-axis (2.785) and imaginary-axis (2.828) limits.
        let r = half_disc_radius();
        assert!((2.0..2.785).contains(&r), "{r}");
    }

    #[test]
    fn torque_series_rejects_nan_and_disorder() {
        let s = TorqueSeries {
            time_s: vec![0.0, 1.0],
            torque_n_m: vec![1.0, f64::NAN],
        };
        assert!(s.check().unwrap_err().to_string().contains("sample 1"));
        let s = TorqueSeries {
            time_s: vec![0.0, 0.0],
            torque_n_m: vec![1.0, 1.0],
        };
        assert!(s.check().is_err());
        let s = TorqueSeries {
            time_s: vec![0.0, 1.0, 2.0],
            torque_n_m: vec![0.0, 10.0, 30.0],
        };
        let mut i = TorqueCursor { s: &s, i: 0 };
        assert_eq!(i.at(0.5), 5.0);
        assert_eq!(i.at(1.5), 20.0);
        assert_eq!(i.at(3.0), 30.0);
        assert_eq!(i.at(0.25), 2.5);
    }
}
