//! The turbine: rotor geometry, blade, air density, operating speed and pitch (paper Table 1).
//!
//! Two turbines ship with the crate: [`Turbine::paper`] (the paper's 1.5 MW rotor with a
//! reconstructed low-tip-speed-ratio blade, see `design.rs`) and [`Turbine::nrel5mw`] (the NREL
//! 5 MW reference rotor from the ROSCO test deck, the validation rotor).

use std::f64::consts::PI;

use crate::{AeroError, BemSwitches, Blade, RotorConstants};

/// A horizontal-axis rotor with everything the BEM needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Turbine {
    /// Short name (`paper`, `nrel5mw`, or the file name).
    pub name: String,
    /// Where the data came from (one line).
    pub provenance: String,
    /// Number of blades (>= 1).
    pub n_blades: usize,
    /// Hub radius (blade root), m.
    pub hub_radius_m: f64,
    /// Tip radius measured along the blade from the apex, m.
    pub tip_radius_m: f64,
    /// Hub height above ground, m.
    pub hub_height_m: f64,
    /// Overhang: distance of the rotor apex upwind of the tower axis, m (positive upwind).
    pub overhang_m: f64,
    /// Shaft tilt, rad (positive: nose up, rotor face turned towards the sky).
    pub tilt_rad: f64,
    /// Cone angle, rad (positive: blades coned upwind, away from the tower).
    pub cone_rad: f64,
    /// Air density, kg/m^3.
    pub rho_kg_m3: f64,
    /// The blade (all blades are identical).
    pub blade: Blade,
    /// Rotor speed used when a run does not set one, rpm.
    pub rotor_speed_rpm: f64,
    /// Collective pitch used when a run does not set one, rad (positive towards feather).
    pub pitch_rad: f64,
    /// BEM physics switches.
    pub switches: BemSwitches,
}

impl Turbine {
    /// Check every parameter; the message names the offending value.
    pub fn validate(&self) -> Result<(), AeroError> {
        let t = |m: String| Err(AeroError::Turbine(m));
        if self.n_blades == 0 || self.n_blades > 10 {
            return t(format!("n_blades = {} must be in [1, 10]", self.n_blades));
        }
        if !(self.tip_radius_m.is_finite() && self.tip_radius_m > 0.0) {
            return t(format!(
                "tip_radius_m = {} must be positive",
                self.tip_radius_m
            ));
        }
        if !(self.hub_radius_m.is_finite()
            && self.hub_radius_m > 0.0
            && self.hub_radius_m < self.tip_radius_m)
        {
            return t(format!(
                "hub_radius_m = {} must be in (0, tip_radius_m = {})",
                self.hub_radius_m, self.tip_radius_m
            ));
        }
        if !(self.hub_height_m.is_finite() && self.hub_height_m > 0.0) {
            return t(format!(
                "hub_height_m = {} must be positive",
                self.hub_height_m
            ));
        }
        if !self.overhang_m.is_finite() {
            return t("overhang_m is not finite".into());
        }
        for (n, v) in [("tilt", self.tilt_rad), ("cone", self.cone_rad)] {
            if !(v.is_finite() && v.abs() <= 30f64.to_radians()) {
                return t(format!(
                    "{n} = {} deg must be in [-30, 30] deg",
                    v.to_degrees()
                ));
            }
        }
        if !(self.rho_kg_m3.is_finite() && self.rho_kg_m3 > 0.0) {
            return t(format!("rho_kg_m3 = {} must be positive", self.rho_kg_m3));
        }
        if !(self.rotor_speed_rpm.is_finite() && self.rotor_speed_rpm > 0.0) {
            return t(format!(
                "rotor_speed_rpm = {} must be positive",
                self.rotor_speed_rpm
            ));
        }
        check_pitch(self.pitch_rad)?;
        self.blade.validate(self.hub_radius_m, self.tip_radius_m)
    }

    /// Rotor speed in rad/s at `rpm`.
    pub fn omega_rad_s(rpm: f64) -> f64 {
        rpm * PI / 30.0
    }

    /// Radius of the swept disc, m (tip radius times cos(cone), as CCBlade).
    pub fn rotor_radius_m(&self) -> f64 {
        self.tip_radius_m * self.cone_rad.cos()
    }

    /// Swept area, m^2.
    pub fn swept_area_m2(&self) -> f64 {
        PI * self.rotor_radius_m().powi(2)
    }

    /// Rotor speed in rpm that gives tip-speed ratio `tsr` at `wind_speed_m_s`.
    pub fn rpm_for_tsr(&self, tsr: f64, wind_speed_m_s: f64) -> f64 {
        tsr * wind_speed_m_s / self.rotor_radius_m() * 30.0 / PI
    }

    /// Constants the element solver needs.
    pub fn constants(&self) -> RotorConstants {
        RotorConstants {
            n_blades: self.n_blades as f64,
            hub_radius_m: self.hub_radius_m,
            tip_radius_m: self.tip_radius_m,
            rho_kg_m3: self.rho_kg_m3,
            switches: self.switches,
        }
    }
}

/// Pitch must lie in [-30, 90] deg.
pub(crate) fn check_pitch(pitch_rad: f64) -> Result<(), AeroError> {
    if pitch_rad.is_finite() && (-30.0..=90.0).contains(&pitch_rad.to_degrees()) {
        Ok(())
    } else {
        Err(AeroError::OperatingPoint(format!(
            "pitch = {} deg out of range: allowed [-30, 90] deg",
            pitch_rad.to_degrees()
        )))
    }
}
