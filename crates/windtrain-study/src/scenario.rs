//! The scenario: every input of one run, with the paper's values as defaults.

use serde::{Deserialize, Serialize};
use windtrain_core::validate::{non_negative, positive};
use windtrain_core::{ConfigError, Validate};

/// Time settings of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationConfig {
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Initial transient discarded from statistics, s.
    pub transient_s: f64,
    /// Output sample rate of time series, Hz.
    pub output_rate_hz: f64,
    /// Turbulence seed.
    pub seed: u64,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        SimulationConfig {
            duration_s: 20.0,
            transient_s: 2.0,
            output_rate_hz: 200.0,
            seed: 1,
        }
    }
}

impl Validate for SimulationConfig {
    fn validate(&self) -> Result<(), ConfigError> {
        positive("simulation.duration_s", self.duration_s, "s")?;
        non_negative("simulation.transient_s", self.transient_s, "s")?;
        positive("simulation.output_rate_hz", self.output_rate_hz, "Hz")?;
        if self.transient_s >= self.duration_s {
            return Err(ConfigError::inconsistent(
                &["simulation.transient_s", "simulation.duration_s"],
                format!(
                    "the transient ({} s) must be shorter than the run ({} s)",
                    self.transient_s, self.duration_s
                ),
            ));
        }
        Ok(())
    }
}

/// Every input of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Durations, output rate and seed.
    pub simulation: SimulationConfig,
}

impl Validate for Scenario {
    fn validate(&self) -> Result<(), ConfigError> {
        self.simulation.validate()
    }
}
