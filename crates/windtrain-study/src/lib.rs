//! The study: one scenario from wind to rotor to gearbox, and the paper's analyses (sections 3-4).
//!
//! Stage 4 of the windtrain pipeline. Work in progress: see issue 6.

pub mod scenario;

pub use scenario::{Scenario, SimulationConfig};
