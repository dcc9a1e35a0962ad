//! Turbulent wind over the rotor plane (paper section 2.3, eqs. 23-36).
//!
//! Stage 1 of the windtrain pipeline. Work in progress: see issue 3. The [`Inflow`] trait is the
//! contract with the aerodynamics stage.

pub mod inflow;

pub use inflow::{Inflow, UniformInflow};
