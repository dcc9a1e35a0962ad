//! The turbine: rotor geometry, blade, air density, operating speed and pitch (paper Table 1).
//!
//! Two turbines ship with the crate: [`Turbine::paper`] (the paper's 1.5 MW rotor with a
//! reconstructed low-tip-speed-ratio blade, see `design.rs`) and [`Turbine::nrel5mw`] (the NREL
//! 5 MW reference rotor from the ROSCO test deck, the validation rotor). Each carries the
//! [`Drivetrain`] data the rotor-speed degree of freedom and the controllers need (inertias,
//! gearbox ratio, efficiencies, rated power and speed).

use std::f64::consts::PI;

use windtrain_core::ConfigError;
use windtrain_core::validate::in_range;

use crate::{AeroError, BemSwitches, Blade, RotorConstants};

/// A horizontal-axis rotor with everything the BEM needs.
///
/// Serialised by serde field by field, the drivetrain whole (torsional shaft and controller file
/// included); [`Turbine::to_json`] and [`Turbine::from_json`] are the one stored form (the
/// Python module's pickle), exact to the last bit of every float.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// Drivetrain data (inertia, gearbox, generator); `None` for a turbine file that gives none
    /// (controlled runs then need `[turbine.drivetrain]` in full).
    pub drivetrain: Option<Drivetrain>,
}

/// Drivetrain data for the rotor-speed degree of freedom `J dOmega/dt = T_aero - i T_gen / eta_gb`
/// and the controllers. `J = rotor_inertia + i^2 generator_inertia` (referred to the low-speed
/// shaft).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drivetrain {
    /// Blades and hub about the shaft axis, kg m^2.
    pub rotor_inertia_kg_m2: f64,
    /// Generator rotor about the high-speed shaft, kg m^2.
    pub generator_inertia_kg_m2: f64,
    /// Gearbox ratio high-speed / low-speed shaft speed, -.
    pub gearbox_ratio: f64,
    /// Gearbox efficiency, - (the same in generating and motoring, as ElastoDyn's `GBoxEff`).
    pub gearbox_efficiency: f64,
    /// Generator efficiency mechanical -> electrical, -.
    pub generator_efficiency: f64,
    /// Rated electrical power, W.
    pub rated_power_w: f64,
    /// Rated rotor (low-speed shaft) speed, rpm.
    pub rated_rotor_speed_rpm: f64,
    /// Drivetrain torsional spring between rotor and generator, referred to the low-speed shaft
    /// (ElastoDyn `DTTorSpr` with `DrTrDOF = True`), N m/rad; absent: a rigid shaft (the
    /// one-mass model `J dOmega/dt = T_aero - i T_gen / eta_gb`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torsional_stiffness_n_m_per_rad: Option<f64>,
    /// Drivetrain torsional damper (ElastoDyn `DTTorDmp`), N m s/rad (used only with a spring).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub torsional_damping_n_m_s_per_rad: f64,
    /// Generator degree of freedom (ElastoDyn `GenDOF`); `false` (the rotor speed is fixed)
    /// refuses the variable-speed mode.
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub generator_dof: bool,
    /// The controller input file the deck's ServoDyn names (`DLL_InFile`, resolved against the
    /// ServoDyn file); a variable-speed run with `discon = "nrel5mw"` (the default) uses it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller_file: Option<String>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn yes() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// NREL 5 MW rotor inertia about the shaft as ElastoDyn computes it from the deck (blade mass
/// `BMassDen x AdjBlMs` at the centres of `BldNodes` = 17 equal elements, `HubRad` offset,
/// `cos^2(PreCone)`, plus `HubIner`): the `Rotor Inertia` of ElastoDyn's summary file,
/// 38 677 040.613 kg m^2 (checked against the deck in `files.rs`' tests).
pub const NREL5MW_ROTOR_INERTIA_KG_M2: f64 = 38_677_040.612_880_25;

/// NREL 5 MW blade: second mass moment about the rotor axis, kg m^2, from the ElastoDyn blade
/// file of the ROSCO deck (`BMassDen` x `AdjBlMs` = 1.04536, trapezoid rule over
/// `r = HubRad + BlFract (TipRad - HubRad)`, 49 stations; blade mass 17 609 kg by the same rule).
pub const NREL5MW_BLADE_INERTIA_KG_M2: f64 = 12_811_749.0;

impl Drivetrain {
    /// NREL 5 MW, the numbers the deck gives (ElastoDyn `GenIner` 534.116 kg m^2, `GBRatio` 97,
    /// `GBoxEff` 100 %, `DTTorSpr` 8.67637e8 N m/rad, `DTTorDmp` 6.215e6 N m s/rad, rotor inertia
    /// [`NREL5MW_ROTOR_INERTIA_KG_M2`]; ServoDyn `GenEff` 94.4 %; DISCON.IN `VS_RtPwr` 5 MW and
    /// `PC_RefSpd` 122.90967 rad/s / 97 = 12.1 rpm), so J = 43 702 538 kg m^2 = ROSCO's
    /// `WE_Jtot`. [`crate::Turbine::nrel5mw`] reads the same numbers from the embedded deck.
    pub fn nrel5mw() -> Drivetrain {
        Drivetrain {
            rotor_inertia_kg_m2: NREL5MW_ROTOR_INERTIA_KG_M2,
            generator_inertia_kg_m2: 534.116,
            gearbox_ratio: 97.0,
            gearbox_efficiency: 1.0,
            generator_efficiency: 0.944,
            rated_power_w: 5.0e6,
            rated_rotor_speed_rpm: 122.90967 / 97.0 * 30.0 / PI,
            torsional_stiffness_n_m_per_rad: Some(8.67637e8),
            torsional_damping_n_m_s_per_rad: 6.215e6,
            generator_dof: true,
            controller_file: None,
        }
    }

    /// The paper's 1.5 MW turbine. Paper: gearbox ratio 5.727 (its planetary stage, the only
    /// stage modelled), rated 1.5 MW at 11 rpm. Chosen here (the paper gives none): rotor inertia
    /// scaled from the NREL 5 MW rotor by (R/R_5MW)^5 = (38.75/63)^5 (mass ~ R^3, radius of
    /// gyration ~ R): 3.40e6 kg m^2; generator inertia such that its low-speed-shaft equivalent
    /// equals that of the WindPACT 1.5 MW baseline (`GenIner` 53.036 kg m^2 x `GBRatio` 87.965^2
    /// = 4.104e5 kg m^2): 4.104e5 / 5.727^2 = 12 512 kg m^2 on the planetary output shaft;
    /// efficiencies 1 (the paper's 1.5 MW is the shaft power its gear stage carries).
    pub fn paper() -> Drivetrain {
        let rotor = (3.0 * NREL5MW_BLADE_INERTIA_KG_M2 + 115_926.0) * (38.75f64 / 63.0).powi(5);
        Drivetrain {
            rotor_inertia_kg_m2: rotor,
            generator_inertia_kg_m2: 53.036 * 87.965f64.powi(2) / 5.727f64.powi(2),
            gearbox_ratio: 5.727,
            gearbox_efficiency: 1.0,
            generator_efficiency: 1.0,
            rated_power_w: 1.5e6,
            rated_rotor_speed_rpm: 11.0,
            torsional_stiffness_n_m_per_rad: None,
            torsional_damping_n_m_s_per_rad: 0.0,
            generator_dof: true,
            controller_file: None,
        }
    }

    /// Inertia of rotor, hub and generator referred to the low-speed shaft, kg m^2.
    pub fn lss_inertia_kg_m2(&self) -> f64 {
        self.rotor_inertia_kg_m2 + self.gearbox_ratio.powi(2) * self.generator_inertia_kg_m2
    }

    /// Check every value; the message names the field, its value and the allowed range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        in_range(
            "drivetrain.rotor_inertia_kg_m2",
            self.rotor_inertia_kg_m2,
            1.0,
            1e12,
            "kg m^2",
        )?;
        in_range(
            "drivetrain.generator_inertia_kg_m2",
            self.generator_inertia_kg_m2,
            0.0,
            1e10,
            "kg m^2",
        )?;
        in_range(
            "drivetrain.gearbox_ratio",
            self.gearbox_ratio,
            1.0,
            1000.0,
            "-",
        )?;
        in_range(
            "drivetrain.gearbox_efficiency",
            self.gearbox_efficiency,
            0.5,
            1.0,
            "-",
        )?;
        in_range(
            "drivetrain.generator_efficiency",
            self.generator_efficiency,
            0.5,
            1.0,
            "-",
        )?;
        in_range(
            "drivetrain.rated_power_w",
            self.rated_power_w,
            1e3,
            1e9,
            "W",
        )?;
        in_range(
            "drivetrain.rated_rotor_speed_rpm",
            self.rated_rotor_speed_rpm,
            0.1,
            100.0,
            "rpm",
        )?;
        if let Some(k) = self.torsional_stiffness_n_m_per_rad {
            in_range(
                "drivetrain.torsional_stiffness_n_m_per_rad",
                k,
                1.0,
                1e15,
                "N m/rad",
            )?;
        }
        in_range(
            "drivetrain.torsional_damping_n_m_s_per_rad",
            self.torsional_damping_n_m_s_per_rad,
            0.0,
            1e15,
            "N m s/rad",
        )?;
        Ok(())
    }
}

/// Slowest rotor speed a run may use, rpm.
pub const MIN_ROTOR_SPEED_RPM: f64 = 1e-3;
/// Fastest rotor speed a run may use, rpm (a multi-megawatt rotor turns at 5..20 rpm, a small
/// one near 60; beyond 100 rpm the BEM gives absurd loads, e.g. Cp -4e13 at 1e6 rpm).
pub const MAX_ROTOR_SPEED_RPM: f64 = 100.0;

/// The one bound on a rotor speed, whatever the entry point (`--rpm`, `turbine.rotor_speed_rpm`,
/// a turbine TOML's `rotor_speed_rpm`, an ElastoDyn `RotSpeed`, the controller's initial speed):
/// [`MIN_ROTOR_SPEED_RPM`, `MAX_ROTOR_SPEED_RPM`] rpm. The error names `field`.
pub fn check_rotor_speed_rpm(field: &str, rpm: f64) -> Result<(), ConfigError> {
    in_range(field, rpm, MIN_ROTOR_SPEED_RPM, MAX_ROTOR_SPEED_RPM, "rpm")
}

/// Largest tip radius a turbine may have, m (today's largest rotors are near 150 m).
pub const MAX_TIP_RADIUS_M: f64 = 500.0;
/// Largest fluid density a turbine may have, kg/m^3 (sea water, for a tidal rotor, is 1025).
pub const MAX_RHO_KG_M3: f64 = 2000.0;

impl Turbine {
    /// This turbine as JSON bytes, every field (see the type's docs); floats are written in
    /// their shortest exact form and read back with `float_roundtrip`, so
    /// `from_json(to_json(t)) == t` bit for bit.
    pub fn to_json(&self) -> Result<Vec<u8>, AeroError> {
        serde_json::to_vec(self).map_err(|e| AeroError::Turbine(format!("cannot serialise: {e}")))
    }

    /// A turbine from the bytes of [`Turbine::to_json`], validated as a loaded turbine is: a
    /// damaged or crafted state is an error naming the field (or the line and column of the
    /// text), never a panic.
    pub fn from_json(bytes: &[u8]) -> Result<Self, AeroError> {
        let mut de = serde_json::Deserializer::from_slice(bytes);
        let t: Turbine = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let (path, inner) = (e.path().to_string(), e.into_inner());
            AeroError::Parse {
                file: "turbine state".into(),
                line: inner.line(),
                message: format!("{path}: {inner}"),
            }
        })?;
        t.validate()?;
        Ok(t)
    }

    /// Check every parameter; the message names the offending value.
    pub fn validate(&self) -> Result<(), AeroError> {
        let t = |m: String| Err(AeroError::Turbine(m));
        if self.n_blades == 0 || self.n_blades > 10 {
            return t(format!("n_blades = {} must be in [1, 10]", self.n_blades));
        }
        // Bounded above: at 1e308 m the rotor's area and loads overflow to NaN in a turbine that
        // validated (found by crates/windtrain-aero/tests/fuzz_files.rs).
        if !(self.tip_radius_m.is_finite()
            && self.tip_radius_m > 0.0
            && self.tip_radius_m <= MAX_TIP_RADIUS_M)
        {
            return t(format!(
                "tip_radius_m = {} must be positive and at most {MAX_TIP_RADIUS_M} m",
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
        // The tip must clear the ground: a hub lower than the rotor radius sends the blade
        // through it, and the wind there is not defined (review row TT01).
        if !(self.hub_height_m.is_finite() && self.hub_height_m > self.rotor_radius_m()) {
            return t(format!(
                "hub_height_m = {} m must exceed the rotor radius {} m (tip_radius_m cos(cone)): \
                 the blade tip would pass below the ground",
                self.hub_height_m,
                self.rotor_radius_m()
            ));
        }
        if !(self.rho_kg_m3.is_finite() && self.rho_kg_m3 > 0.0 && self.rho_kg_m3 <= MAX_RHO_KG_M3)
        {
            return t(format!(
                "rho_kg_m3 = {} must be positive and at most {MAX_RHO_KG_M3} kg/m^3",
                self.rho_kg_m3
            ));
        }
        // The same bound as `--rpm` (a deck's 1e6 rpm ran with Cp -4.3e13: review defect 6);
        // a turbine error, so a file's loader names the file in front of it.
        check_rotor_speed_rpm("rotor_speed_rpm", self.rotor_speed_rpm)
            .map_err(|e| AeroError::Turbine(e.to_string()))?;
        check_pitch(self.pitch_rad)?;
        if let Some(d) = &self.drivetrain {
            d.validate()?;
        }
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

#[cfg(test)]
mod state_tests {
    use super::*;

    /// Issue 24 item 3: the stored form keeps every field bit for bit, the torsional drivetrain
    /// and controller file included (the bindings' own format dropped them), and a damaged state
    /// is an error that names the field.
    #[test]
    fn json_state_round_trips_every_bit() {
        let mut t = Turbine::nrel5mw().unwrap();
        // Floats whose decimal text is long: the neighbours of round values and 0.1 + 0.2.
        for c in &mut t.blade.chord_m {
            *c = f64::from_bits(c.to_bits() + 1);
        }
        t.rho_kg_m3 = 1.2 + f64::EPSILON;
        t.pitch_rad = 0.1 + 0.2;
        t.tilt_rad = -0.0;
        let d = t.drivetrain.as_mut().unwrap();
        d.torsional_stiffness_n_m_per_rad = Some(867_637_000.0 / 3.0);
        d.torsional_damping_n_m_s_per_rad = 6_215_000.0 / 7.0;
        d.generator_dof = false;
        d.controller_file = Some("DISCON.IN".into());
        let back = Turbine::from_json(&t.to_json().unwrap()).unwrap();
        assert_eq!(back, t);
        let bits = |t: &Turbine| {
            let mut v: Vec<u64> = [t.rho_kg_m3, t.pitch_rad, t.tilt_rad, t.hub_height_m]
                .iter()
                .chain(&t.blade.chord_m)
                .chain(&t.blade.twist_rad)
                .chain(t.blade.polars.iter().flat_map(|p| p.cl.iter().chain(&p.cd)))
                .map(|x| x.to_bits())
                .collect();
            let d = t.drivetrain.as_ref().unwrap();
            v.push(d.torsional_stiffness_n_m_per_rad.unwrap().to_bits());
            v.push(d.torsional_damping_n_m_s_per_rad.to_bits());
            v
        };
        assert_eq!(bits(&back), bits(&t));
        assert_eq!(back.to_json().unwrap(), t.to_json().unwrap());

        let mut v: serde_json::Value = serde_json::from_slice(&t.to_json().unwrap()).unwrap();
        v["blade"]["chord_m"][3] = serde_json::json!("wide");
        let e = Turbine::from_json(v.to_string().as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("blade.chord_m[3]"), "{e}");
        v["blade"]["chord_m"][3] = serde_json::json!(-1.0);
        assert!(Turbine::from_json(v.to_string().as_bytes()).is_err());
        let mut v: serde_json::Value = serde_json::from_slice(&t.to_json().unwrap()).unwrap();
        v["blade"]["polars"][0]["alpha_rad"] = serde_json::json!([0.0, 1.0]);
        assert!(Turbine::from_json(v.to_string().as_bytes()).is_err());
    }
}
