//! One-point turbulence spectra: the paper's Kaimal surface-layer form (eq. 26, reduced frequency
//! eq. 24) scaled by the friction velocity, and the IEC 61400-1 Ed. 3 Kaimal model.
//!
//! All spectra are one-sided, in m^2/s^2 per Hz, so that the variance is the integral over
//! f in (0, inf). Paper form with kappa = f z / U(z):
//! - f S_u / u_*^2 = 105 kappa / (1 + 33 kappa)^(5/3)      -> sigma_u^2 = (105/22) u_*^2
//! - f S_v / u_*^2 = 17 kappa / (1 + 9.5 kappa)^(5/3)      -> sigma_v^2 = (51/19) u_*^2
//! - f S_w / u_*^2 = 2.1 kappa / (1 + 5.3 kappa^(5/3))     -> sigma_w^2 ~ 1.530 u_*^2
//! - f Co_uw / u_*^2 = -14 kappa / (1 + 9.6 kappa)^(7/3)   -> <u'w'> = -(35/32) u_*^2
//!
//! U(z) in kappa is the power-law profile with the configured exponent whether or not the
//! `wind_shear` switch is on, so that toggling the mean-flow switches never changes the turbulence.

use crate::config::{IecClass, SpectrumModel, TurbulenceLevel, WindConfig};

/// von Karman constant used by the log law, dimensionless.
pub const VON_KARMAN: f64 = 0.4;

/// sigma_u / u_* of the paper spectrum: sqrt(105/22), dimensionless.
pub fn paper_sigma_u_per_u_star() -> f64 {
    (105.0_f64 / 22.0).sqrt()
}

/// sigma_w^2 / u_*^2 of the paper spectrum: 2.1 * 5.3^(-3/5) * (3 pi / 5) / sin(3 pi / 5).
pub fn paper_w_variance_per_u_star_sq() -> f64 {
    let p = 0.6 * std::f64::consts::PI;
    2.1 * 5.3_f64.powf(-0.6) * p / p.sin()
}

/// Evaluated spectral model of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectra {
    /// Which model.
    pub model: SpectrumModel,
    /// Friction velocity u_*, m/s (paper model; for IEC the equivalent sigma_u / 2.18).
    pub friction_velocity_m_s: f64,
    /// Longitudinal standard deviation over the full band, m/s (at hub height).
    pub sigma_u_m_s: f64,
    /// IEC integral length scales L_u, L_v, L_w, m.
    pub iec_length_m: [f64; 3],
    /// Hub-height mean speed, m/s.
    pub hub_speed_m_s: f64,
    /// Hub height, m.
    pub hub_height_m: f64,
    /// Power-law exponent used for U(z) in the reduced frequency.
    pub shear_exponent: f64,
    /// Whether the uw co-spectrum is kept (paper model only).
    pub uw: bool,
}

/// IEC 61400-1 Ed. 3 turbulence scale parameter Lambda_1, m.
pub fn iec_lambda1_m(hub_height_m: f64) -> f64 {
    if hub_height_m < 60.0 {
        0.7 * hub_height_m
    } else {
        42.0
    }
}

impl Spectra {
    /// The spectra of a configuration.
    pub fn new(cfg: &WindConfig) -> Self {
        let u = cfg.mean_speed_m_s;
        let ratio = paper_sigma_u_per_u_star();
        let sigma_u = match cfg.turbulence_level {
            TurbulenceLevel::LogLaw { roughness_m } => {
                ratio * VON_KARMAN * u / (cfg.hub_height_m / roughness_m).ln()
            }
            TurbulenceLevel::FrictionVelocity {
                friction_velocity_m_s,
            } => ratio * friction_velocity_m_s,
            TurbulenceLevel::IecClass { class } => iec_ntm_sigma_u(class, u),
            TurbulenceLevel::Intensity {
                turbulence_intensity,
            } => turbulence_intensity * u,
        };
        let l1 = iec_lambda1_m(cfg.hub_height_m);
        Spectra {
            model: cfg.spectrum,
            friction_velocity_m_s: sigma_u / ratio,
            sigma_u_m_s: sigma_u,
            iec_length_m: [8.1 * l1, 2.7 * l1, 0.66 * l1],
            hub_speed_m_s: u,
            hub_height_m: cfg.hub_height_m,
            shear_exponent: cfg.shear_exponent,
            uw: cfg.uw_cross_spectrum && cfg.spectrum == SpectrumModel::Paper,
        }
    }

    /// Mean speed U(z) used in the reduced frequency, m/s (exact power law).
    pub fn profile_speed_m_s(&self, z_m: f64) -> f64 {
        self.hub_speed_m_s * (z_m.max(1e-3) / self.hub_height_m).powf(self.shear_exponent)
    }

    /// Full-band standard deviations of u, v, w, m/s (height-independent for both models).
    pub fn sigmas_m_s(&self) -> [f64; 3] {
        match self.model {
            SpectrumModel::Paper => {
                let us = self.friction_velocity_m_s;
                [
                    us * paper_sigma_u_per_u_star(),
                    us * (51.0_f64 / 19.0).sqrt(),
                    us * paper_w_variance_per_u_star_sq().sqrt(),
                ]
            }
            SpectrumModel::Iec => [
                self.sigma_u_m_s,
                0.8 * self.sigma_u_m_s,
                0.5 * self.sigma_u_m_s,
            ],
        }
    }

    /// Full-band <u'w'>, m^2/s^2 (zero for IEC or when the cross-spectrum is off).
    pub fn uw_covariance_m2_s2(&self) -> f64 {
        if self.uw {
            -35.0 / 32.0 * self.friction_velocity_m_s.powi(2)
        } else {
            0.0
        }
    }

    /// One-sided PSD of component `c` (0 = u, 1 = v, 2 = w) at frequency `f_hz` and height `z_m`,
    /// m^2/s^2/Hz.
    pub fn psd(&self, c: usize, f_hz: f64, z_m: f64) -> f64 {
        match self.model {
            SpectrumModel::Paper => {
                let u = self.profile_speed_m_s(z_m);
                let tau = z_m / u; // kappa = f tau
                let k = f_hz * tau;
                let us2 = self.friction_velocity_m_s.powi(2);
                // S = u*^2 / f * g(kappa) = u*^2 tau g(kappa) / kappa
                us2 * tau
                    * match c {
                        0 => 105.0 / (1.0 + 33.0 * k).powf(5.0 / 3.0),
                        1 => 17.0 / (1.0 + 9.5 * k).powf(5.0 / 3.0),
                        _ => 2.1 / (1.0 + 5.3 * k.powf(5.0 / 3.0)),
                    }
            }
            SpectrumModel::Iec => {
                let s = self.sigmas_m_s()[c.min(2)];
                let tau = self.iec_length_m[c.min(2)] / self.hub_speed_m_s;
                4.0 * s * s * tau / (1.0 + 6.0 * f_hz * tau).powf(5.0 / 3.0)
            }
        }
    }

    /// One-sided uw co-spectrum at `f_hz` and `z_m`, m^2/s^2/Hz (negative; zero if not modelled).
    pub fn co_uw(&self, f_hz: f64, z_m: f64) -> f64 {
        if !self.uw {
            return 0.0;
        }
        let u = self.profile_speed_m_s(z_m);
        let tau = z_m / u;
        let k = f_hz * tau;
        -self.friction_velocity_m_s.powi(2) * tau * 14.0 / (1.0 + 9.6 * k).powf(7.0 / 3.0)
    }

    /// One-point u-w coherency Co_uw / sqrt(S_u S_w) at `f_hz`, `z_m` (dimensionless, in (-1, 0]).
    pub fn uw_coherency(&self, f_hz: f64, z_m: f64) -> f64 {
        let co = self.co_uw(f_hz, z_m);
        if co == 0.0 {
            return 0.0;
        }
        let d = (self.psd(0, f_hz, z_m) * self.psd(2, f_hz, z_m)).sqrt();
        if d > 0.0 {
            (co / d).clamp(-1.0, 1.0)
        } else {
            0.0
        }
    }
}

/// IEC 61400-1 Ed. 3 normal turbulence model sigma_1 = I_ref (0.75 V_hub + 5.6), m/s.
pub fn iec_ntm_sigma_u(class: IecClass, hub_speed_m_s: f64) -> f64 {
    class.i_ref() * (0.75 * hub_speed_m_s + 5.6)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrate a PSD over (0, inf) with the substitution f = exp(x) (trapezoid in log f).
    fn integral(f: impl Fn(f64) -> f64) -> f64 {
        let (a, b, n) = (-25.0_f64, 30.0_f64, 400_000);
        let h = (b - a) / n as f64;
        (0..=n)
            .map(|i| {
                let x = a + h * i as f64;
                let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                w * f(x.exp()) * x.exp()
            })
            .sum::<f64>()
            * h
    }

    #[test]
    fn paper_spectrum_integrals_match_closed_forms() {
        // Closed forms from NOTES.md: sigma_u ~ 2.18 u*, sigma_v ~ 1.64 u*, sigma_w ~ 1.24 u*,
        // <u'w'> ~ -1.09 u*^2. The quadrature error of 2e5 log-spaced points is < 1e-6 relative.
        let s = Spectra::new(&WindConfig::default());
        let us2 = s.friction_velocity_m_s.powi(2);
        for (c, tgt) in s.sigmas_m_s().iter().enumerate() {
            let v = integral(|f| s.psd(c, f, 60.0));
            assert!(
                (v / (tgt * tgt) - 1.0).abs() < 1e-5,
                "{c}: {v} vs {}",
                tgt * tgt
            );
        }
        let uw = integral(|f| s.co_uw(f, 100.0));
        assert!((uw / (-35.0 / 32.0 * us2) - 1.0).abs() < 1e-5);
        assert!((paper_sigma_u_per_u_star() - 2.18).abs() < 0.01);
        assert!((paper_w_variance_per_u_star_sq().sqrt() - 1.24).abs() < 0.01);
    }

    #[test]
    fn iec_spectrum_integrates_to_sigma() {
        let cfg = WindConfig {
            spectrum: SpectrumModel::Iec,
            turbulence_level: TurbulenceLevel::IecClass { class: IecClass::A },
            ..WindConfig::default()
        };
        let s = Spectra::new(&cfg);
        assert!((s.sigma_u_m_s - 0.16 * (0.75 * 11.0 + 5.6)).abs() < 1e-12);
        for c in 0..3 {
            let v = integral(|f| s.psd(c, f, 83.0));
            assert!((v / s.sigmas_m_s()[c].powi(2) - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn uw_coherency_is_a_valid_correlation() {
        let s = Spectra::new(&WindConfig::default());
        for i in 0..400 {
            let f = 1e-4 * 1.05_f64.powi(i);
            let r = s.uw_coherency(f, 50.0);
            // The maximum |r| of eq. 26 is 0.9670 at kappa = 0.0115 (evaluated on 2e5 log-spaced kappa).
            assert!(r <= 0.0 && r > -0.968, "{f}: {r}");
        }
    }
}
