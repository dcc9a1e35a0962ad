//! The ISO inputs of a rating (a TOML or JSON file for `windtrain rate --config`), with the
//! defaults and their sources. A factor left unset is computed by the standard's method; a value
//! given is used as it is and reported as "given".

use serde::{Deserialize, Serialize};
use windtrain_core::validate::{in_range, in_range_usize, positive};
use windtrain_core::{ConfigError, Validate};

use crate::bearing::PlanetBearing;
use crate::material::{LongLife, Material};

/// Everything a rating needs besides the geometry and the loads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RatingConfig {
    /// Application factor K_A (ISO 6336-1; given; 1.0 for a measured or simulated load
    /// spectrum, IEC 61400-4).
    pub application_factor: f64,
    /// Dynamic factor K_v; unset: ISO 6336-1 method B (needs the member inertias).
    pub dynamic_factor: Option<f64>,
    /// Face load factor K_Hbeta; unset: ISO 6336-1 method C from `misalignment_um`.
    pub face_load_factor: Option<f64>,
    /// Effective initial equivalent misalignment F_betax, um; unset: f_ma = f_Hbeta of the
    /// accuracy grade and f_sh = 0 (ISO 6336-1 method C with no shaft deflection).
    pub misalignment_um: Option<f64>,
    /// Transverse load factor K_Halpha (= K_Falpha); unset: ISO 6336-1 method B.
    pub transverse_load_factor: Option<f64>,
    /// ISO 1328-1 accuracy grade, 3 to 12 (the deviations f_pt, f_falpha, f_Hbeta).
    pub accuracy_grade: u8,
    /// Tip relief C_a, um; unset: the running-in amount C_ay of ISO 6336-1.
    pub tip_relief_um: Option<f64>,
    /// Kinematic viscosity of the oil at 40 C, mm^2/s (ISO VG 320).
    pub viscosity_40_mm2_s: f64,
    /// Mean peak-to-valley flank roughness Rz of the pair, um (ground flanks: Rz 6 = 6 Ra 1).
    pub flank_roughness_rz_um: f64,
    /// Root roughness Rz, um.
    pub root_roughness_rz_um: f64,
    /// Basic rack root radius rho_fP / m_n (ISO 53 profile A: 0.38).
    pub root_radius_coefficient: f64,
    /// Material of every gear.
    pub material: Material,
    /// Long-life branch of the S-N curves.
    pub long_life: LongLife,
    /// Design life, years of operation (20 as IEC 61400-1).
    pub design_life_years: f64,
    /// Minimum safety factor for pitting S_Hmin (IEC 61400-4: 1.25).
    pub min_safety_pitting: f64,
    /// Minimum safety factor for the tooth root S_Fmin (IEC 61400-4: 1.56).
    pub min_safety_bending: f64,
    /// Number of helices per mesh: 2 rates the herringbone, 1 one helix alone (single helical;
    /// spur with a helix angle of 0).
    pub helices: usize,
    /// The planet bearings.
    pub bearing: PlanetBearing,
}

impl Default for RatingConfig {
    fn default() -> Self {
        RatingConfig {
            application_factor: 1.0,
            dynamic_factor: None,
            face_load_factor: None,
            misalignment_um: None,
            transverse_load_factor: None,
            accuracy_grade: 6,
            tip_relief_um: None,
            viscosity_40_mm2_s: 320.0,
            flank_roughness_rz_um: 6.0,
            root_roughness_rz_um: 10.0,
            root_radius_coefficient: 0.38,
            material: Material::default(),
            long_life: LongLife::Standard,
            design_life_years: 20.0,
            min_safety_pitting: 1.25,
            min_safety_bending: 1.56,
            helices: 2,
            bearing: PlanetBearing::default(),
        }
    }
}

/// Hours in a year of continuous operation (365.25 days), h.
pub const HOURS_PER_YEAR: f64 = 8766.0;

impl RatingConfig {
    /// The design life in hours.
    pub fn design_life_h(&self) -> f64 {
        self.design_life_years * HOURS_PER_YEAR
    }
}

fn optional(field: &str, v: Option<f64>, lo: f64, hi: f64, unit: &str) -> Result<(), ConfigError> {
    v.map_or(Ok(()), |x| in_range(field, x, lo, hi, unit))
}

impl Validate for RatingConfig {
    fn validate(&self) -> Result<(), ConfigError> {
        in_range("application_factor", self.application_factor, 1.0, 3.0, "")?;
        optional("dynamic_factor", self.dynamic_factor, 1.0, 3.0, "")?;
        optional("face_load_factor", self.face_load_factor, 1.0, 3.0, "")?;
        optional("misalignment_um", self.misalignment_um, 0.0, 500.0, "um")?;
        optional(
            "transverse_load_factor",
            self.transverse_load_factor,
            1.0,
            3.0,
            "",
        )?;
        in_range_usize("accuracy_grade", self.accuracy_grade as usize, 3, 12)?;
        optional("tip_relief_um", self.tip_relief_um, 0.0, 500.0, "um")?;
        in_range(
            "viscosity_40_mm2_s",
            self.viscosity_40_mm2_s,
            10.0,
            2000.0,
            "mm^2/s",
        )?;
        in_range(
            "flank_roughness_rz_um",
            self.flank_roughness_rz_um,
            0.1,
            40.0,
            "um",
        )?;
        in_range(
            "root_roughness_rz_um",
            self.root_roughness_rz_um,
            0.1,
            40.0,
            "um",
        )?;
        in_range(
            "root_radius_coefficient",
            self.root_radius_coefficient,
            0.05,
            0.5,
            "",
        )?;
        self.material
            .validate()
            .map_err(|e| e.prefixed("material"))?;
        in_range(
            "design_life_years",
            self.design_life_years,
            0.01,
            100.0,
            "years",
        )?;
        in_range("min_safety_pitting", self.min_safety_pitting, 0.5, 5.0, "")?;
        in_range("min_safety_bending", self.min_safety_bending, 0.5, 5.0, "")?;
        in_range_usize("helices", self.helices, 1, 2)?;
        positive("design_life_years", self.design_life_years, "years")?;
        self.bearing.validate().map_err(|e| e.prefixed("bearing"))
    }
}
