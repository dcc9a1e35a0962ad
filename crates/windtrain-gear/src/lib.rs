//! Herringbone planetary gear dynamics (paper section 2.2, eqs. 1-22 and 39-40, Table 2).
//!
//! Stage 3 of the windtrain pipeline: a lumped-parameter model of a herringbone planetary stage
//! (ring fixed, carrier driven, sun output) with left/right helical halves, 8N + 20 DOF.
//!
//! - [`config`]: [`GearboxConfig`] (Table 2 and documented defaults) and [`GearSimConfig`].
//! - [`geometry`]: radii, pressure and base helix angles.
//! - [`iso6336`]: ISO 6336-1 method B mesh stiffness (eqs. 18-19).
//! - [`errors`]: gear error sources (pin errors, run-out, tooth thickness, ISO 1328 preset) and
//!   the excitation they give.
//! - [`contact_line`]: helical mesh stiffness from the contact-line length.
//! - [`model`]: mesh vectors and assembly of M, C, K ([`GearModel`], eqs. 3-17, 20).
//! - [`statics`]: K q = F with the rigid-body mode removed; static load sharing.
//! - [`modes`]: natural frequencies and planet-phase classification.
//! - [`loadsharing`]: the one home of eqs. 39-40 (sl_i, the global SL and its window statistics),
//!   the whole-planet sharing and K_gamma.
//! - [`mod@simulate`]: fixed-step RK4 with a sparse right-hand side and transmission errors
//!   (eqs. 21-22), output through a [`Recorder`].
//! - [`discrete`]: exact discretisation of the linear constant-stiffness model (the
//!   `integrator = "exact"` option for long runs).

pub mod config;
pub mod contact_line;
pub mod discrete;
pub mod errors;
pub mod geometry;
pub mod iso6336;
pub mod loadsharing;
pub mod model;
pub mod modes;
pub mod simulate;
pub mod statics;

pub use config::{
    BoundaryCondition, GearIntegrator, GearSimConfig, GearboxConfig, MeshStiffnessModel,
    MeshStiffnessVariation,
};
pub use contact_line::ContactLine;
pub use errors::{ErrorSources, Iso1328Preset, iso1328_preset};
pub use geometry::Geometry;
pub use loadsharing::{
    GlobalLoadSharing, PerMesh, PerMeshSide, PlanetSharing, WindowAccumulator, WindowStats,
};
pub use model::{Central, GearModel, Layout, MeshKind, Side};
pub use modes::{MODAL_TOLERANCE, ModalAnalysis, Mode, ModeClass};
pub use simulate::{
    FullRecorder, GearRun, Integration, LimitMethod, NoRecorder, Recorder, Sample, StepLimit,
    TorqueSeries, integrate, simulate, stability_limit,
};
pub use statics::StaticSolution;

use windtrain_core::{Cancelled, ConfigError};

/// Errors of the gear stage.
#[derive(Debug, thiserror::Error)]
pub enum GearError {
    /// Invalid configuration (names the field).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A user step above the step at which the fastest undamped mode is surely RK4-unstable.
    #[error(
        "step_s = {step_s:.4e} s is above {limit_s:.4e} s, an upper bound of the RK4 stability limit of this gearbox (its stiffest degree of freedom is already unstable there: 2 sqrt(2) / omega); use a smaller step_s (the damped limit is lower still) or leave it unset for the automatic step"
    )]
    StepAboveLimit {
        /// The requested step in s.
        step_s: f64,
        /// The bound 2 sqrt(2) / omega_d in s.
        limit_s: f64,
    },
    /// The load-sharing window carries no net positive load (eq. 39 divides by it).
    #[error(
        "the load-sharing window t in [{window_start_s}, {window_end_s}] s has no net positive load: mean carrier torque {mean_torque_n_m:.4e} N m is not above {} of the nominal {nominal_torque_n_m:.4e} N m (or every sample has an unloaded mesh set); load sharing is undefined, give a positive driving torque",
        crate::simulate::MIN_LOAD_FRACTION
    )]
    NoLoad {
        /// Window start in s.
        window_start_s: f64,
        /// Window end in s.
        window_end_s: f64,
        /// Mean carrier torque over the window in N m.
        mean_torque_n_m: f64,
        /// Nominal carrier torque (input_power_w / carrier speed) in N m.
        nominal_torque_n_m: f64,
    },
    /// A static mesh force is tensile: the teeth would separate.
    #[error(
        "static mesh force of {mesh} ({kind} mesh, {side} helix, planet {planet}) is tensile ({force_n:.4e} N): the teeth lose contact, which this linear static solution cannot represent; reduce the error or the load asymmetry, or simulate with contact_loss = true"
    )]
    ContactLoss {
        /// Half-mesh name, e.g. `rp_L_planet2`.
        mesh: String,
        /// `sun-planet` or `ring-planet`.
        kind: &'static str,
        /// `left` or `right`.
        side: &'static str,
        /// Planet, 1-based.
        planet: usize,
        /// The static normal force in N (negative).
        force_n: f64,
    },
    /// The integration became non-finite or grew without bound.
    #[error(
        "simulation diverged at t = {time_s:.6} s with step {step_s:.4e} s ({reason}); try step_s = {suggested_step_s:.4e} or check the stiffness and damping values"
    )]
    Diverged {
        /// Simulated time of detection in s.
        time_s: f64,
        /// Step used in s.
        step_s: f64,
        /// A smaller step to try in s.
        suggested_step_s: f64,
        /// What was detected.
        reason: String,
    },
    /// The model itself is unstable (an eigenvalue with positive real part).
    #[error(
        "the linear model is unstable: eigenvalue {re:.4e} + {im:.4e} i has a positive real part"
    )]
    Unstable {
        /// Real part in 1/s.
        re: f64,
        /// Imaginary part in rad/s.
        im: f64,
    },
    /// Bad torque series.
    #[error("torque series: {0}")]
    Torque(String),
    /// A numerical decomposition failed.
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// Cancelled through the progress handle.
    #[error(transparent)]
    Cancelled(#[from] Cancelled),
}

impl windtrain_core::HasKind for GearError {
    /// Configuration, a step above the stability limit and a bad torque series are input; a
    /// divergence, an unstable model or a failed decomposition failed.
    fn kind(&self) -> windtrain_core::ErrorKind {
        use windtrain_core::ErrorKind as K;
        match self {
            GearError::Config(_)
            | GearError::StepAboveLimit { .. }
            | GearError::Torque(_)
            | GearError::NoLoad { .. }
            | GearError::ContactLoss { .. } => K::Input,
            GearError::Diverged { .. } | GearError::Unstable { .. } | GearError::Numerical(_) => {
                K::Failed
            }
            GearError::Cancelled(_) => K::Cancelled,
        }
    }

    fn field(&self) -> Option<&str> {
        match self {
            GearError::Config(c) => c.field(),
            GearError::StepAboveLimit { .. } => Some("step_s"),
            // The driving torque (a torque argument, or the rotor's in a scenario) is the input
            // at fault when the load-sharing window carries no net load.
            GearError::Torque(_) | GearError::NoLoad { .. } => Some("torque"),
            _ => None,
        }
    }
}
