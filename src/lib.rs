//! windtrain: what turbulent wind does to a wind turbine's herringbone planetary gearbox.
//!
//! The facade re-exports the stage crates, one per pipeline stage:
//!
//! - [`wind`]: turbulent, sheared, tower-shadowed inflow over the rotor plane;
//! - [`aero`]: blade element momentum rotor aerodynamics, hub torque in time;
//! - [`gear`]: the lumped-parameter herringbone planetary gear model;
//! - [`study`]: the scenario that chains them and the paper's analyses;
//! - [`core`]: configuration loading, validation, progress and cancellation.

pub use windtrain_aero as aero;
pub use windtrain_core as core;
pub use windtrain_gear as gear;
pub use windtrain_study as study;
pub use windtrain_wind as wind;

/// Version of the windtrain workspace (the Python module reports the same).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
