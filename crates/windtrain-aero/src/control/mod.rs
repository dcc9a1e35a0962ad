//! Turbine control for the time march (issue 11): which of the rotor speed and the blade pitch
//! are prescribed and which come from a controller, and the controllers themselves.
//!
//! - [`ControlMode::Prescribed`] (default, the paper's runs): constant speed and pitch from the
//!   turbine; the march is exactly the uncontrolled one.
//! - [`ControlMode::VariableSpeed`]: the rotor speed is a degree of freedom,
//!   `J dOmega/dt = T_aero - i T_gen / eta_gb` ([`crate::Drivetrain`]), generator torque and
//!   collective pitch from the ROSCO-structured baseline controller ([`rosco`]) with the gains
//!   and limits of a ROSCO `DISCON.IN` ([`crate::discon`]).
//! - [`ControlMode::FixedSpeedPitch`]: speed prescribed, pitch from a PI loop on power that holds
//!   the rated power above rated ([`fixed_speed`]), the paper turbine's regulation.
//!
//! Building blocks (filters, PI, limits) are in [`blocks`].

pub mod blocks;
pub mod fixed_speed;
pub mod rosco;

use serde::{Deserialize, Serialize};
use windtrain_core::validate::in_range;
use windtrain_core::{ConfigError, Validate};

pub use fixed_speed::{FixedSpeedConfig, FixedSpeedController};
pub use rosco::{RoscoController, RoscoParams};

/// Which quantities a controller sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControlMode {
    /// Constant rotor speed and pitch (the turbine's), no controller.
    #[default]
    Prescribed,
    /// Rotor-speed degree of freedom; generator torque and pitch from the `DISCON.IN` controller.
    VariableSpeed,
    /// Prescribed speed; pitch from the PI power loop.
    FixedSpeedPitch,
}

/// Control settings of a time-marching run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlConfig {
    /// Which quantities are controlled.
    pub mode: ControlMode,
    /// ROSCO `DISCON.IN` for `variable-speed`: `"nrel5mw"` (the shipped NREL 5 MW file) or a path.
    pub discon: String,
    /// Initial rotor speed, rpm (absent: the turbine's rotor speed).
    pub initial_rotor_speed_rpm: Option<f64>,
    /// Initial collective pitch, deg (absent: the turbine's pitch).
    pub initial_pitch_deg: Option<f64>,
    /// Settings of `fixed-speed-pitch`.
    pub fixed_speed: FixedSpeedConfig,
}

impl Default for ControlConfig {
    fn default() -> Self {
        ControlConfig {
            mode: ControlMode::Prescribed,
            discon: "nrel5mw".into(),
            initial_rotor_speed_rpm: None,
            initial_pitch_deg: None,
            fixed_speed: FixedSpeedConfig::default(),
        }
    }
}

impl Validate for ControlConfig {
    fn path_fields() -> &'static [windtrain_core::config::PathField] {
        &[windtrain_core::config::PathField {
            path: "discon",
            keywords: &["nrel5mw"],
        }]
    }

    fn validate(&self) -> Result<(), ConfigError> {
        if let Some(w) = self.initial_rotor_speed_rpm {
            crate::turbine::check_rotor_speed_rpm("control.initial_rotor_speed_rpm", w)?;
        }
        if let Some(b) = self.initial_pitch_deg {
            in_range("control.initial_pitch_deg", b, -30.0, 90.0, "deg")?;
        }
        if self.mode == ControlMode::VariableSpeed && self.discon.trim().is_empty() {
            return Err(ConfigError::out_of_range(
                "control.discon",
                "\"\"",
                "\"nrel5mw\" or the path of a ROSCO DISCON.IN",
            ));
        }
        self.fixed_speed.validate()
    }
}
