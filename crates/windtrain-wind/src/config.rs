//! Configuration of the wind stage (paper section 2.3, Table 1) with the paper's values as defaults.
//!
//! Three independent switches at the top (`turbulence`, `wind_shear`, `tower_shadow`) let the
//! study remove one factor at a time (eq. 41). Everything the paper leaves open has a documented
//! default here and in `docs/model.md`: roughness length for the friction velocity, shear
//! exponent, tower radii, grid size, duration and step.

use serde::{Deserialize, Serialize};
use windtrain_core::validate::{in_range, in_range_usize, non_negative, positive};
use windtrain_core::{ConfigError, Validate};

pub use crate::scaling::ScaleIec;

/// Rotor radius of the paper's 1.5 MW turbine (Table 1), m: the default grid covers it.
pub const PAPER_ROTOR_RADIUS_M: f64 = 38.75;

/// One-point turbulence spectrum model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpectrumModel {
    /// The paper's Kaimal surface-layer form scaled by the friction velocity (eq. 26), with the
    /// uw co-spectrum; reduced frequency uses the height of each point.
    Paper,
    /// IEC 61400-1 Ed. 3 Kaimal model (sigma_v = 0.8 sigma_u, sigma_w = 0.5 sigma_u, length scales
    /// from hub height); the standard defines no uw cross-spectrum.
    Iec,
}

/// Spatial coherence model (eqs. 27-28 or IEC 61400-1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoherenceModel {
    /// exp(-C_y f |dy| / U) exp(-C_z f |dz| / U) with eq. 28's constants: separable.
    PaperProduct,
    /// exp(-f sqrt((C_y dy)^2 + (C_z dz)^2) / U) with eq. 28's constants (Davenport form).
    PaperDavenport,
    /// IEC 61400-1 Ed. 3 exponential coherence for u; the same form for v and w with coherence
    /// length scaled by the component's integral scale (pyconturb's `iec3d` reading).
    Iec,
    /// No spatial coherence: every point independent.
    None,
}

/// How the cross-spectral matrix is factored per frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FactorisationPath {
    /// The fastest exact path for the chosen coherence: diagonal (none), Kronecker (separable),
    /// circulant embedding (separation-only).
    Auto,
    /// Dense Cholesky of the N x N coherence matrix per component (reference path).
    Dense,
    /// Kronecker product of the lateral and vertical factors (separable coherence only).
    Kronecker,
    /// Circulant embedding with 2-D FFTs (coherence depending on the separation vector only).
    Circulant,
}

/// IEC 61400-1 turbulence category (reference intensity at 15 m/s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IecClass {
    /// I_ref = 0.16.
    A,
    /// I_ref = 0.14.
    B,
    /// I_ref = 0.12.
    C,
}

impl IecClass {
    /// Reference turbulence intensity I_ref (dimensionless).
    pub fn i_ref(self) -> f64 {
        match self {
            IecClass::A => 0.16,
            IecClass::B => 0.14,
            IecClass::C => 0.12,
        }
    }
}

/// How strong the turbulence is: fixes the friction velocity (paper spectrum) or sigma_u (IEC).
///
/// The two are linked by the paper spectrum's exact ratio sigma_u = sqrt(105/22) u_* (about 2.18),
/// so each choice works with either spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TurbulenceLevel {
    /// Friction velocity from the log law at hub height: u_* = 0.4 U_hub / ln(H / z0).
    LogLaw {
        /// Surface roughness length z0, m (default 0.03 m: open farmland).
        roughness_m: f64,
    },
    /// A given friction velocity.
    FrictionVelocity {
        /// u_*, m/s.
        friction_velocity_m_s: f64,
    },
    /// IEC 61400-1 Ed. 3 normal turbulence model: sigma_u = I_ref (0.75 U_hub + 5.6 m/s).
    IecClass {
        /// Turbulence category A, B or C.
        class: IecClass,
    },
    /// A given longitudinal turbulence intensity sigma_u / U_hub.
    Intensity {
        /// sigma_u / U_hub (dimensionless).
        turbulence_intensity: f64,
    },
}

/// Mean-profile form of the wind shear.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShearForm {
    /// Exact power law (eqs. 30-31).
    PowerLaw,
    /// The paper's third-order Taylor expansion (eq. 32), only as an option.
    Taylor,
}

/// Configuration of the wind field (section `wind` of a scenario). Defaults: the paper's values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WindConfig {
    /// Turbulent fluctuations on (off: the field is pure mean flow and generation is instant).
    pub turbulence: bool,
    /// Power-law wind shear on (off: uniform mean speed; turbulence statistics unchanged).
    pub wind_shear: bool,
    /// Potential-flow tower shadow on the lower half of the disc on (eqs. 34-36).
    pub tower_shadow: bool,
    /// Mean wind speed at hub height V_H, m/s.
    pub mean_speed_m_s: f64,
    /// Hub height H, m (Table 1: 83 m).
    pub hub_height_m: f64,
    /// Grid points laterally (y).
    pub grid_ny: usize,
    /// Grid points vertically (z).
    pub grid_nz: usize,
    /// Lateral extent of the grid, centred on the rotor axis, m.
    pub grid_width_m: f64,
    /// Vertical extent of the grid, centred on the hub, m.
    pub grid_height_m: f64,
    /// Length of the turbulent time series, s (the field repeats with this period).
    pub duration_s: f64,
    /// Time step of the turbulent time series, s.
    pub dt_s: f64,
    /// Random seed of the turbulence phases.
    pub seed: u64,
    /// One-point spectrum model.
    pub spectrum: SpectrumModel,
    /// Turbulence strength (friction velocity or sigma_u).
    pub turbulence_level: TurbulenceLevel,
    /// Spatial coherence model for u, v and w.
    pub coherence: CoherenceModel,
    /// Coherences below this value are set to zero before factoring (subnormal guard), dimensionless.
    pub coherence_floor: f64,
    /// Keep the uw co-spectrum of the paper spectrum in the cross-spectral matrix.
    pub uw_cross_spectrum: bool,
    /// Factorisation path (auto picks the fastest exact one).
    pub factorisation: FactorisationPath,
    /// Power-law shear exponent alpha_w (eq. 30), dimensionless.
    pub shear_exponent: f64,
    /// Exact power law or the paper's Taylor expansion.
    pub shear_form: ShearForm,
    /// Tower radius at the top (hub height), m (Table 4 sweeps 0.6..1.0 m).
    pub tower_top_radius_m: f64,
    /// Tower radius at the ground, m.
    pub tower_base_radius_m: f64,
    /// Upstream distance l of the rotor plane from the tower axis (overhang), m (Table 1: 3.3 m).
    pub overhang_m: f64,
    /// Refuse to generate when the memory estimate exceeds this, MiB (0: the machine's available memory).
    pub memory_limit_mib: f64,
    /// Add a hub point (y = 0, z = hub height) to the synthesis, coherent with the grid (as
    /// TurbSim writes it); forces the dense path.
    pub hub_point: bool,
    /// Tower points below the grid at y = 0, spaced by the grid dz going down from the grid bottom
    /// (TurbSim's tower line); 0 = none; forces the dense path.
    pub tower_points: usize,
    /// Variance scaling after synthesis (TurbSim `ScaleIEC`): `none` (default, as TurbSim's
    /// sample inputs), `hub` (one factor per component from the hub point) or `each-point`.
    pub scale_iec: ScaleIec,
}

impl Default for WindConfig {
    fn default() -> Self {
        WindConfig {
            turbulence: true,
            wind_shear: true,
            tower_shadow: true,
            mean_speed_m_s: 11.0,
            hub_height_m: 83.0,
            grid_ny: 32,
            grid_nz: 32,
            grid_width_m: 80.0,
            grid_height_m: 80.0,
            duration_s: 600.0,
            dt_s: 0.1,
            seed: 1,
            spectrum: SpectrumModel::Paper,
            turbulence_level: TurbulenceLevel::LogLaw { roughness_m: 0.03 },
            coherence: CoherenceModel::PaperProduct,
            coherence_floor: 1e-12,
            uw_cross_spectrum: true,
            factorisation: FactorisationPath::Auto,
            shear_exponent: 0.2,
            shear_form: ShearForm::PowerLaw,
            tower_top_radius_m: 1.0,
            tower_base_radius_m: 2.0,
            overhang_m: 3.3,
            memory_limit_mib: 0.0,
            hub_point: false,
            tower_points: 0,
            scale_iec: ScaleIec::None,
        }
    }
}

impl WindConfig {
    /// Number of time steps of the turbulent series, round(duration / dt).
    pub fn n_steps(&self) -> usize {
        (self.duration_s / self.dt_s).round().max(0.0) as usize
    }

    /// Height of the lowest grid row, m.
    pub fn grid_bottom_m(&self) -> f64 {
        self.hub_height_m - 0.5 * self.grid_height_m
    }

    /// Vertical grid spacing dz, m.
    pub fn grid_dz_m(&self) -> f64 {
        self.grid_height_m / (self.grid_nz.max(2) - 1) as f64
    }

    /// Number of points synthesised besides the grid (hub point + tower points).
    pub fn n_extra_points(&self) -> usize {
        usize::from(self.hub_point) + self.tower_points
    }

    /// Extra points [y, z], m, in synthesis order: the hub point (if on), then the tower points
    /// from the top (one dz below the grid bottom) downwards.
    pub fn extra_points_m(&self) -> Vec<[f64; 2]> {
        let mut v = Vec::with_capacity(self.n_extra_points());
        if self.hub_point {
            v.push([0.0, self.hub_height_m]);
        }
        let dz = self.grid_dz_m();
        for k in 1..=self.tower_points {
            v.push([0.0, self.grid_bottom_m() - k as f64 * dz]);
        }
        v
    }
}

/// `value` in (0, hi] `unit`, named `field`.
fn in_range_open_low(field: &str, value: f64, hi: f64, unit: &str) -> Result<(), ConfigError> {
    positive(field, value, unit)?;
    if value > hi {
        return Err(ConfigError::out_of_range(
            field,
            windtrain_core::validate::number(value),
            &format!("(0, {hi}] {unit}"),
        ));
    }
    Ok(())
}

impl Validate for WindConfig {
    // Long on purpose: literal range checks, read as such by the config-docs generator.
    #[allow(clippy::too_many_lines)]
    fn validate(&self) -> Result<(), ConfigError> {
        in_range("mean_speed_m_s", self.mean_speed_m_s, 0.1, 100.0, "m/s")?;
        in_range("hub_height_m", self.hub_height_m, 1.0, 1000.0, "m")?;
        in_range_usize("grid_ny", self.grid_ny, 2, 1024)?;
        in_range_usize("grid_nz", self.grid_nz, 2, 1024)?;
        // Upper bounds: a grid over a rotor (the .bts format stores the spacing as f32; 1e300 m
        // would be written as inf and refused by the reader).
        in_range_open_low("grid_width_m", self.grid_width_m, 100_000.0, "m")?;
        in_range_open_low("grid_height_m", self.grid_height_m, 100_000.0, "m")?;
        if self.grid_bottom_m() <= 0.0 {
            return Err(ConfigError::inconsistent(
                &["grid_height_m", "hub_height_m"],
                format!(
                    "the grid reaches below the ground (lowest row at {} m); make grid_height_m < 2 hub_height_m",
                    self.grid_bottom_m()
                ),
            ));
        }
        in_range_open_low("dt_s", self.dt_s, 3600.0, "s")?;
        positive("duration_s", self.duration_s, "s")?;
        if self.n_steps() < 4 {
            return Err(ConfigError::inconsistent(
                &["duration_s", "dt_s"],
                format!(
                    "duration_s / dt_s = {} gives fewer than 4 time steps",
                    self.duration_s / self.dt_s
                ),
            ));
        }
        if self.n_steps() > 100_000_000 {
            // Both fields named: in a scenario the duration comes from simulation.duration_s and
            // the step is what the user set.
            return Err(ConfigError::inconsistent(
                &["duration_s", "dt_s"],
                format!(
                    "duration_s / dt_s = {} / {} = {:e} time steps is more than the limit of 1e8",
                    self.duration_s,
                    self.dt_s,
                    self.duration_s / self.dt_s
                ),
            ));
        }
        match self.turbulence_level {
            TurbulenceLevel::LogLaw { roughness_m } => {
                positive("turbulence_level.roughness_m", roughness_m, "m")?;
                if roughness_m >= 0.1 * self.hub_height_m {
                    return Err(ConfigError::out_of_range(
                        "turbulence_level.roughness_m",
                        roughness_m,
                        &format!(
                            "(0, {}) m (a tenth of the hub height)",
                            0.1 * self.hub_height_m
                        ),
                    ));
                }
            }
            TurbulenceLevel::FrictionVelocity {
                friction_velocity_m_s,
            } => in_range(
                "turbulence_level.friction_velocity_m_s",
                friction_velocity_m_s,
                0.0,
                10.0,
                "m/s",
            )?,
            TurbulenceLevel::IecClass { .. } => {}
            TurbulenceLevel::Intensity {
                turbulence_intensity,
            } => in_range(
                "turbulence_level.turbulence_intensity",
                turbulence_intensity,
                0.0,
                1.0,
                "",
            )?,
        }
        in_range("coherence_floor", self.coherence_floor, 0.0, 1e-3, "")?;
        in_range("shear_exponent", self.shear_exponent, -0.5, 1.0, "")?;
        // 100 m is ten times any turbine's overhang; 1e300 overflowed the tower-shadow flow to NaN
        in_range_open_low("overhang_m", self.overhang_m, 100.0, "m")?;
        positive("tower_top_radius_m", self.tower_top_radius_m, "m")?;
        positive("tower_base_radius_m", self.tower_base_radius_m, "m")?;
        for (name, r) in [
            ("tower_top_radius_m", self.tower_top_radius_m),
            ("tower_base_radius_m", self.tower_base_radius_m),
        ] {
            if r >= self.overhang_m {
                // both named: either may be the one to change
                return Err(ConfigError::inconsistent(
                    &[name, "overhang_m"],
                    format!(
                        "{name} = {} m reaches the rotor plane {} m upwind of the tower axis: \
                         the tower must stay behind it (radius < overhang_m)",
                        windtrain_core::validate::number(r),
                        windtrain_core::validate::number(self.overhang_m)
                    ),
                ));
            }
        }
        non_negative("memory_limit_mib", self.memory_limit_mib, "MiB")?;
        if self.memory_limit_mib > 0.0 && self.memory_limit_mib < 1.0 {
            // no field fits in less than a MiB: such a limit only refuses every run later
            return Err(ConfigError::out_of_range(
                "memory_limit_mib",
                windtrain_core::validate::number(self.memory_limit_mib),
                "0 (the available memory) or [1, inf) MiB",
            ));
        }
        in_range_usize("tower_points", self.tower_points, 0, 1024)?;
        let lowest = self.grid_bottom_m() - self.tower_points as f64 * self.grid_dz_m();
        if self.tower_points > 0 && lowest <= 0.0 {
            return Err(ConfigError::inconsistent(
                &["tower_points", "grid_height_m", "grid_nz"],
                format!(
                    "{} tower points spaced by dz = {} m below the grid bottom at {} m reach {} m, \
                     at or below the ground; use at most {} tower points",
                    self.tower_points,
                    self.grid_dz_m(),
                    self.grid_bottom_m(),
                    lowest,
                    ((self.grid_bottom_m() / self.grid_dz_m()).ceil() as usize).saturating_sub(1)
                ),
            ));
        }
        if self.n_extra_points() > 0
            && matches!(
                self.factorisation,
                FactorisationPath::Kronecker | FactorisationPath::Circulant
            )
        {
            return Err(ConfigError::inconsistent(
                &["factorisation", "hub_point", "tower_points"],
                "hub and tower points break the regular grid: use factorisation = \"auto\" or \"dense\"",
            ));
        }
        if self.factorisation == FactorisationPath::Kronecker
            && self.coherence != CoherenceModel::PaperProduct
            && self.coherence != CoherenceModel::None
        {
            return Err(ConfigError::inconsistent(
                &["factorisation", "coherence"],
                "the kronecker path needs a separable coherence (paper-product or none)",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use windtrain_core::ConfigFormat;

    #[test]
    fn defaults_are_valid_and_round_trip() {
        let c = WindConfig::default();
        c.validate().unwrap();
        for f in [ConfigFormat::Toml, ConfigFormat::Json] {
            let s = windtrain_core::to_string(&c, f).unwrap();
            let back: WindConfig = windtrain_core::from_str_strict(&s, f).unwrap();
            assert_eq!(back, c);
        }
    }

    #[test]
    fn bad_input_names_the_field() {
        let cases: &[(&str, &str)] = &[
            ("grid_ny=1", "grid_ny"),
            ("dt_s=0", "dt_s"),
            ("duration_s=-1", "duration_s"),
            ("shear_exponent=3", "shear_exponent"),
            ("tower_top_radius_m=4", "tower_top_radius_m"),
            ("tower_base_radius_m=3.3", "tower_base_radius_m"),
        ];
        for (set, field) in cases {
            let e = windtrain_core::load::<WindConfig>(None, &[set.to_string()]).unwrap_err();
            assert!(e.to_string().contains(field), "{set}: {e}");
        }
        let e = windtrain_core::load::<WindConfig>(
            None,
            &[
                "factorisation=\"kronecker\"".into(),
                "coherence=\"iec\"".into(),
            ],
        )
        .unwrap_err();
        assert!(e.to_string().contains("factorisation"), "{e}");
        let e =
            windtrain_core::load::<WindConfig>(None, &["grid_height_m=170".into()]).unwrap_err();
        assert!(e.to_string().contains("grid_height_m"), "{e}");
        let c = WindConfig {
            turbulence_level: TurbulenceLevel::Intensity {
                turbulence_intensity: -0.1,
            },
            ..WindConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("turbulence_intensity"), "{e}");
        // 80 m grid over 32 rows from 43 m: dz = 80/31 m, so at most 16 tower points stay above
        // ground (43 - 16 * 2.58 = 1.7 m; 17 reaches -0.9 m).
        let ok = WindConfig {
            tower_points: 16,
            ..WindConfig::default()
        };
        ok.validate().unwrap();
        let c = WindConfig {
            tower_points: 17,
            ..WindConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("tower_points"), "{e}");
        let c = WindConfig {
            hub_point: true,
            factorisation: FactorisationPath::Kronecker,
            ..WindConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("hub_point"), "{e}");
    }

    #[test]
    fn tagged_level_from_toml() {
        let c: WindConfig = windtrain_core::from_str_strict(
            "turbulence_level = { kind = \"iec-class\", class = \"B\" }\nspectrum = \"iec\"\n",
            ConfigFormat::Toml,
        )
        .unwrap();
        assert_eq!(
            c.turbulence_level,
            TurbulenceLevel::IecClass { class: IecClass::B }
        );
    }
}
