//! windtrain: what turbulent wind does to a wind turbine's herringbone planetary gearbox.
//!
//! The facade re-exports the crates, the stages first and the rooms above them:
//!
//! - [`core`]: configuration loading, validation, progress and cancellation, output folders;
//! - [`wind`]: turbulent, sheared, tower-shadowed inflow over the rotor plane;
//! - [`aero`]: blade element momentum rotor aerodynamics and control, hub torque in time;
//! - [`gear`]: the lumped-parameter herringbone planetary gear model;
//! - [`fatigue`]: rainflow, damage-equivalent loads, load duration, K_gamma (plain arrays);
//! - [`report`]: SVG figures and the self-contained HTML page (no physics);
//! - [`study`]: the scenario that chains the stages, sweeps, calibration;
//! - [`paper`]: the paper's analyses and their report;
//! - [`campaign`]: IEC design-load campaigns over a wind climate;
//! - [`rating`]: ISO 6336 safety factors and damage per mesh, ISO 281 planet-bearing life.

pub use windtrain_aero as aero;
pub use windtrain_campaign as campaign;
pub use windtrain_core as core;
pub use windtrain_fatigue as fatigue;
pub use windtrain_gear as gear;
pub use windtrain_paper as paper;
pub use windtrain_rating as rating;
pub use windtrain_report as report;
pub use windtrain_study as study;
pub use windtrain_wind as wind;

/// Version of the windtrain workspace (the Python module reports the same).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
