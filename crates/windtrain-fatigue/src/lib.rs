//! Fatigue and load duration: rainflow counting, damage-equivalent loads, the load
//! duration distribution of the carrier torque with its ISO 6336-6 equivalent torque, and the
//! planet load-sharing factor K_gamma per torque bin.
//!
//! Plain data in and out (slices of f64, small serde structs), so the campaign runner, the CLI
//! and the Python layer call the same functions. The paper has no fatigue analysis; every
//! convention here is in docs/model.md, "Fatigue and load duration".
//!
//! - [`mod@rainflow`]: ASTM E1049-85 counting (turning points, three-point method, half cycles);
//! - [`del`]: DELs per series and lifetime-weighted over cases;
//! - [`ldd`]: LDD (time and revolutions per torque bin), T_eq, S-N exponents, K_gamma.

pub mod del;
pub mod error;
pub mod ldd;
pub mod rainflow;

#[cfg(test)]
mod tests;

pub use del::{
    DEFAULT_WOHLER_EXPONENTS, DamageEquivalentLoad, DelConfig, EquivalentCycles, LifetimeCase,
    damage_equivalent_loads, del_from_cycles, lifetime_del,
};
pub use error::FatigueError;
pub use ldd::{
    BENDING_TORQUE_EXPONENT, CONTACT_TORQUE_EXPONENT, KGammaBin, KGammaByTorque, LddCase, LoadBin,
    LoadDuration, Speed, TorqueBins, equivalent_torque_samples, k_gamma_by_torque,
    k_gamma_over_cases, k_gamma_samples, lifetime_load_duration, load_duration, merge_k_gamma,
    standard_k_gamma,
};
pub use rainflow::{RainflowCycles, rainflow, turning_points};
