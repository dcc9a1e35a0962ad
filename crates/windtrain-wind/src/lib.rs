//! Turbulent wind over the rotor plane (paper section 2.3, eqs. 23-36).
//!
//! Stage 1 of the windtrain pipeline: Kaimal spectra (paper eq. 26 or IEC 61400-1), spatial
//! coherence (eqs. 27-28 or IEC), Veers/Shinozuka synthesis with an exact D L factorisation
//! (dense, Kronecker or circulant-embedding paths), power-law shear (eqs. 30-32) and the
//! potential-flow tower shadow (eqs. 34-36). Fields implement [`Inflow`] (defined in
//! `windtrain-core`, re-exported here), the contract with the
//! aerodynamics stage; [`generate`] turns a [`WindConfig`] into a [`WindField`].

pub mod circulant;
pub mod coherence;
pub mod config;
pub mod error;
pub mod field;
pub mod io;
pub mod linalg;
pub mod mean_flow;
pub mod scaling;
pub mod spectrum;
pub mod synthesis;

pub use config::{
    CoherenceModel, FactorisationPath, IecClass, ShearForm, SpectrumModel, TurbulenceLevel,
    WindConfig,
};
pub use error::WindError;
pub use field::{Grid, HubStatistics, SynthesisPath, SynthesisReport, WindField};
pub use io::{
    BtsField, FileFormat, KNOWN_FORMATS, hawc2_complete_seed, read_bts, write_any, write_bts,
    write_hawc2, write_npz,
};
pub use mean_flow::MeanFlow;
pub use scaling::{ScaleIec, ScalingReport};
pub use spectrum::Spectra;
pub use synthesis::{choose_path, generate, grid_of, memory_estimate_bytes};
pub use windtrain_core::inflow::{Inflow, UniformInflow};
