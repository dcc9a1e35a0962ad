//! The turbine's wind climate (IEC 61400-1 Ed. 3/4, section 6.2-6.3): wind class, turbulence
//! category, the long-term distribution of the hub-height mean wind speed, and the wind-speed
//! bins of a design-load campaign with their probabilities and lifetime hours.
//!
//! Classes I / II / III have V_ref = 50 / 42.5 / 37.5 m/s and an annual average V_ave = 0.2 V_ref;
//! turbulence categories A+ / A / B / C have I_ref = 0.18 / 0.16 / 0.14 / 0.12 (normal turbulence
//! model sigma_1 = I_ref (0.75 V_hub + 5.6 m/s)). The speed distribution is Rayleigh with mean
//! V_ave, F(V) = 1 - exp(-pi (V / 2 V_ave)^2), or a user Weibull F(V) = 1 - exp(-(V / A)^k).
//!
//! Bins run from cut-in to cut-out in steps of `bin_width_m_s` (the last bin is shorter when the
//! width does not divide the span). A bin's probability is F(upper) - F(lower); its hours are that
//! probability times the lifetime (365.25-day years). The time below cut-in and above cut-out is
//! either left out and reported apart (`tails = "exclude"`, the default: the turbine does not
//! operate there, so the bins sum to the operating hours only) or folded into the first and last
//! bins (`tails = "fold"`: the bins sum to the whole lifetime). The paper gives no climate; the
//! defaults (class II, category A, 2 m/s bins, 20 years) and the cut-in and cut-out of its
//! turbine (4.5 and 25 m/s, Table 1) are documented in docs/model.md.

use serde::{Deserialize, Serialize};
use windtrain_core::validate::{in_range, positive};
use windtrain_core::{ConfigError, Validate};

/// Hours in a year of 365.25 days, h.
pub const HOURS_PER_YEAR: f64 = 8766.0;

/// IEC 61400-1 wind turbine class (reference wind speed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WindClass {
    /// V_ref = 50 m/s.
    I,
    /// V_ref = 42.5 m/s.
    II,
    /// V_ref = 37.5 m/s.
    III,
}

impl WindClass {
    /// Reference wind speed V_ref, m/s.
    pub fn v_ref_m_s(self) -> f64 {
        match self {
            WindClass::I => 50.0,
            WindClass::II => 42.5,
            WindClass::III => 37.5,
        }
    }

    /// Annual average wind speed at hub height V_ave = 0.2 V_ref, m/s.
    pub fn v_ave_m_s(self) -> f64 {
        0.2 * self.v_ref_m_s()
    }
}

/// IEC 61400-1 turbulence category (reference turbulence intensity at 15 m/s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TurbulenceCategory {
    /// I_ref = 0.18 (Ed. 4).
    #[serde(rename = "A+")]
    APlus,
    /// I_ref = 0.16.
    A,
    /// I_ref = 0.14.
    B,
    /// I_ref = 0.12.
    C,
}

impl TurbulenceCategory {
    /// Reference turbulence intensity I_ref, dimensionless.
    pub fn i_ref(self) -> f64 {
        match self {
            TurbulenceCategory::APlus => 0.18,
            TurbulenceCategory::A => 0.16,
            TurbulenceCategory::B => 0.14,
            TurbulenceCategory::C => 0.12,
        }
    }

    /// Normal turbulence model sigma_1 = I_ref (0.75 V_hub + 5.6 m/s), m/s.
    pub fn sigma_ntm_m_s(self, hub_speed_m_s: f64) -> f64 {
        self.i_ref() * (0.75 * hub_speed_m_s + 5.6)
    }
}

/// Long-term distribution of the hub-height 10-minute mean wind speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum WindDistribution {
    /// Rayleigh with the class's V_ave as mean (IEC 61400-1 eq. 9): Weibull k = 2,
    /// A = 2 V_ave / sqrt(pi).
    Rayleigh,
    /// Weibull with shape k and scale A.
    Weibull {
        /// Shape parameter k, dimensionless.
        shape_k: f64,
        /// Scale parameter A, m/s.
        scale_m_s: f64,
    },
}

/// How the time outside cut-in..cut-out enters the bins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Tails {
    /// Left out of the bins and reported apart (the bins sum to the operating hours).
    Exclude,
    /// Added to the first (below cut-in) and last (above cut-out) bins (the bins sum to the
    /// lifetime).
    Fold,
}

/// The wind climate of a campaign (section `climate`). Defaults: see the module doc.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClimateConfig {
    /// IEC wind class I, II or III.
    pub wind_class: WindClass,
    /// IEC turbulence category A+, A, B or C.
    pub turbulence_category: TurbulenceCategory,
    /// Wind-speed distribution (Rayleigh from the class, or a user Weibull).
    pub distribution: WindDistribution,
    /// Cut-in wind speed, m/s (paper Table 1: 4.5 m/s).
    pub cut_in_m_s: f64,
    /// Cut-out wind speed, m/s (paper Table 1: 25 m/s).
    pub cut_out_m_s: f64,
    /// Width of the wind-speed bins, m/s.
    pub bin_width_m_s: f64,
    /// Design lifetime, years (of 365.25 days).
    pub lifetime_years: f64,
    /// Time below cut-in and above cut-out: `exclude` or `fold`.
    pub tails: Tails,
}

impl Default for ClimateConfig {
    fn default() -> Self {
        ClimateConfig {
            wind_class: WindClass::II,
            turbulence_category: TurbulenceCategory::A,
            distribution: WindDistribution::Rayleigh,
            cut_in_m_s: 4.5,
            cut_out_m_s: 25.0,
            bin_width_m_s: 2.0,
            lifetime_years: 20.0,
            tails: Tails::Exclude,
        }
    }
}

impl Validate for ClimateConfig {
    fn validate(&self) -> Result<(), ConfigError> {
        in_range("cut_in_m_s", self.cut_in_m_s, 0.0, 30.0, "m/s")?;
        in_range("cut_out_m_s", self.cut_out_m_s, 1.0, 70.0, "m/s")?;
        if self.cut_out_m_s <= self.cut_in_m_s {
            return Err(ConfigError::inconsistent(
                &["cut_in_m_s", "cut_out_m_s"],
                format!(
                    "cut-out ({} m/s) must be above cut-in ({} m/s)",
                    self.cut_out_m_s, self.cut_in_m_s
                ),
            ));
        }
        let span = self.cut_out_m_s - self.cut_in_m_s;
        in_range("bin_width_m_s", self.bin_width_m_s, 0.05, span, "m/s")?;
        in_range("lifetime_years", self.lifetime_years, 0.01, 100.0, "years")?;
        if let WindDistribution::Weibull { shape_k, scale_m_s } = self.distribution {
            in_range("distribution.shape_k", shape_k, 0.5, 10.0, "")?;
            in_range("distribution.scale_m_s", scale_m_s, 0.5, 50.0, "m/s")?;
        }
        Ok(())
    }
}

/// One wind-speed bin of a campaign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindBin {
    /// Lower edge, m/s.
    pub lower_m_s: f64,
    /// Upper edge, m/s.
    pub upper_m_s: f64,
    /// Centre, the mean speed simulated for the bin, m/s.
    pub centre_m_s: f64,
    /// Probability of the bin's speeds, F(upper) - F(lower) (plus a folded tail), dimensionless.
    pub probability: f64,
    /// Lifetime hours in the bin, h.
    pub hours: f64,
    /// Normal turbulence model sigma_1 at the bin centre, m/s.
    pub sigma_ntm_m_s: f64,
}

/// The bins of a climate with the time outside them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindBins {
    /// The bins, lowest speed first.
    pub bins: Vec<WindBin>,
    /// Lifetime, h.
    pub lifetime_hours: f64,
    /// Hours below cut-in (0 when folded into the first bin), h.
    pub hours_below_cut_in: f64,
    /// Hours above cut-out (0 when folded into the last bin), h.
    pub hours_above_cut_out: f64,
    /// Weibull shape k used (2 for Rayleigh), dimensionless.
    pub shape_k: f64,
    /// Weibull scale A used, m/s.
    pub scale_m_s: f64,
}

impl ClimateConfig {
    /// Weibull (k, A) of the distribution (Rayleigh: k = 2, A = 2 V_ave / sqrt(pi)), (-, m/s).
    pub fn weibull(&self) -> (f64, f64) {
        match self.distribution {
            WindDistribution::Rayleigh => (
                2.0,
                2.0 * self.wind_class.v_ave_m_s() / std::f64::consts::PI.sqrt(),
            ),
            WindDistribution::Weibull { shape_k, scale_m_s } => (shape_k, scale_m_s),
        }
    }

    /// Cumulative probability F(V) of the hub-height mean speed `v_m_s`, dimensionless.
    pub fn cdf(&self, v_m_s: f64) -> f64 {
        let (k, a) = self.weibull();
        if v_m_s <= 0.0 {
            0.0
        } else {
            -(-(v_m_s / a).powf(k)).exp_m1()
        }
    }

    /// Lifetime, h.
    pub fn lifetime_hours(&self) -> f64 {
        self.lifetime_years * HOURS_PER_YEAR
    }

    /// The campaign's wind-speed bins (validates first).
    pub fn bins(&self) -> Result<WindBins, ConfigError> {
        self.validate()?;
        positive("bin_width_m_s", self.bin_width_m_s, "m/s")?;
        let life = self.lifetime_hours();
        let mut edges = vec![self.cut_in_m_s];
        // Tolerance: a width that divides the span up to rounding gives no sliver bin.
        let eps = 1e-9 * self.bin_width_m_s;
        loop {
            let last = edges[edges.len() - 1];
            let next = last + self.bin_width_m_s;
            if next >= self.cut_out_m_s - eps {
                edges.push(self.cut_out_m_s);
                break;
            }
            edges.push(next);
        }
        let mut bins: Vec<WindBin> = edges
            .windows(2)
            .map(|e| {
                let p = self.cdf(e[1]) - self.cdf(e[0]);
                let c = 0.5 * (e[0] + e[1]);
                WindBin {
                    lower_m_s: e[0],
                    upper_m_s: e[1],
                    centre_m_s: c,
                    probability: p,
                    hours: p * life,
                    sigma_ntm_m_s: self.turbulence_category.sigma_ntm_m_s(c),
                }
            })
            .collect();
        let p_below = self.cdf(self.cut_in_m_s);
        let p_above = 1.0 - self.cdf(self.cut_out_m_s);
        let (mut hb, mut ha) = (p_below * life, p_above * life);
        if self.tails == Tails::Fold {
            let n = bins.len();
            bins[0].probability += p_below;
            bins[0].hours += hb;
            bins[n - 1].probability += p_above;
            bins[n - 1].hours += ha;
            hb = 0.0;
            ha = 0.0;
        }
        let (k, a) = self.weibull();
        Ok(WindBins {
            bins,
            lifetime_hours: life,
            hours_below_cut_in: hb,
            hours_above_cut_out: ha,
            shape_k: k,
            scale_m_s: a,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_table_values() {
        assert_eq!(WindClass::I.v_ref_m_s(), 50.0);
        assert_eq!(WindClass::II.v_ave_m_s(), 8.5);
        assert_eq!(WindClass::III.v_ave_m_s(), 7.5);
        assert_eq!(TurbulenceCategory::APlus.i_ref(), 0.18);
        assert_eq!(TurbulenceCategory::C.i_ref(), 0.12);
    }

    #[test]
    fn rayleigh_mean_is_v_ave() {
        // Weibull mean A Gamma(1 + 1/k); for k = 2, Gamma(1.5) = sqrt(pi) / 2, so the mean is
        // A sqrt(pi) / 2 = V_ave exactly with A = 2 V_ave / sqrt(pi).
        let c = ClimateConfig::default();
        let (k, a) = c.weibull();
        assert_eq!(k, 2.0);
        let mean = a * std::f64::consts::PI.sqrt() / 2.0;
        assert!((mean - 8.5).abs() < 1e-12);
        // IEC's own form of the Rayleigh CDF, 1 - exp(-pi (V / 2 V_ave)^2), at 10 m/s.
        let iec = 1.0 - (-std::f64::consts::PI * (10.0f64 / 17.0).powi(2)).exp();
        assert!((c.cdf(10.0) - iec).abs() < 1e-14);
    }

    #[test]
    fn bin_hours_sum_to_lifetime_with_both_tail_rules() {
        for dist in [
            WindDistribution::Rayleigh,
            WindDistribution::Weibull {
                shape_k: 2.3,
                scale_m_s: 9.1,
            },
        ] {
            let mut c = ClimateConfig {
                distribution: dist,
                bin_width_m_s: 1.7, // does not divide 20.5 m/s: a shorter last bin
                ..ClimateConfig::default()
            };
            let life = 20.0 * 8766.0;
            let b = c.bins().unwrap();
            assert_eq!(b.bins.last().unwrap().upper_m_s, 25.0);
            let inside: f64 = b.bins.iter().map(|x| x.hours).sum();
            // Excluded tails: the bins hold F(25) - F(4.5) of the life, closed form.
            let (k, a) = c.weibull();
            let f = |v: f64| 1.0 - (-(v / a).powf(k)).exp();
            // Tolerance: telescoping sum of ~12 differences of numbers below 1, 1e-12 relative.
            assert!((inside - (f(25.0) - f(4.5)) * life).abs() < 1e-9 * life);
            let total = inside + b.hours_below_cut_in + b.hours_above_cut_out;
            assert!((total - life).abs() < 1e-9 * life, "{total} vs {life}");
            c.tails = Tails::Fold;
            let b = c.bins().unwrap();
            let folded: f64 = b.bins.iter().map(|x| x.hours).sum();
            assert!((folded - life).abs() < 1e-9 * life);
            assert_eq!(b.hours_below_cut_in, 0.0);
            let p: f64 = b.bins.iter().map(|x| x.probability).sum();
            assert!((p - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn even_width_gives_no_sliver_bin() {
        let c = ClimateConfig {
            cut_in_m_s: 3.0,
            cut_out_m_s: 25.0,
            bin_width_m_s: 2.0,
            ..ClimateConfig::default()
        };
        let b = c.bins().unwrap();
        assert_eq!(b.bins.len(), 11);
        assert_eq!(b.bins[0].centre_m_s, 4.0);
        assert_eq!(b.bins[10].centre_m_s, 24.0);
    }

    #[test]
    fn validation_names_field_value_and_range() {
        let c = ClimateConfig {
            cut_out_m_s: 4.0,
            ..ClimateConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("cut_in_m_s") && e.contains("cut_out_m_s"), "{e}");
        let c = ClimateConfig {
            distribution: WindDistribution::Weibull {
                shape_k: 0.1,
                scale_m_s: 8.0,
            },
            ..ClimateConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("distribution.shape_k = 0.1") && e.contains("[0.5, 10]"),
            "{e}"
        );
        let c = ClimateConfig {
            bin_width_m_s: 0.0,
            ..ClimateConfig::default()
        };
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("bin_width_m_s")
        );
    }

    #[test]
    fn strict_toml_with_a_plus_and_weibull() {
        let text = "wind_class = \"I\"\nturbulence_category = \"A+\"\ntails = \"fold\"\n\
                    distribution = { kind = \"weibull\", shape_k = 2.0, scale_m_s = 10.0 }\n";
        let c: ClimateConfig = windtrain_core::config::from_str_strict(
            text,
            windtrain_core::config::ConfigFormat::Toml,
        )
        .unwrap();
        assert_eq!(c.turbulence_category, TurbulenceCategory::APlus);
        assert_eq!(c.weibull(), (2.0, 10.0));
        let bad = windtrain_core::config::from_str_strict::<ClimateConfig>(
            "lifetime_yeras = 25\n",
            windtrain_core::config::ConfigFormat::Toml,
        );
        assert!(bad.is_err());
    }
}
