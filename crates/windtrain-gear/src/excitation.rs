//! The mesh excitation of paper eqs. 21-22 and the gear error sources, in one home.
//!
//! Transmission errors (eqs. 21-22): each half mesh j carries e_j(t) = sum_l A_l cos(l w t) +
//! B_l sin(l w t), w the mesh frequency, with the harmonic phases of eq. 21 (planet position
//! psi_n times the sun or ring tooth count, the sun-ring phase) and eq. 22's stagger gamma on the
//! right helix (`transmission_errors`, `te_phase`).
//!
//! Error sources (not in the paper; all off by default): carrier pinhole position errors
//! (tangential and radial), eccentricity / run-out of the sun, each planet, the ring and the
//! carrier, tooth-thickness errors per planet and mesh, and the ISO 1328-1 grade preset
//! (`tolerance_grade`) that gives them default amplitudes. Equations, frames and signs:
//! docs/model.md, "Gear error sources".
//!
//! Every source is a displacement in the model's carrier-fixed frame:
//!
//! - pin errors and the carrier eccentricity are constant offsets of the planet bearing springs
//!   (radial e_r + E_c cos(phi_c - psi_n), tangential e_t + E_c sin(phi_c - psi_n));
//! - a member's eccentricity moves its teeth by E [cos(phi + w t), sin(phi + w t)] from its
//!   bearing axis, w = (z_r / z_s) Omega_c (sun), -(z_r / z_p) Omega_c (planet, in its xi-eta
//!   frame), -Omega_c (ring); projected onto each mesh through the member's in-plane mesh-vector
//!   entries g: the mesh deflection gains g . e(t);
//! - a tooth-thickness error Delta advances the working flanks along the line of action: the
//!   mesh deflection gains Delta.
//!
//! With the mesh excitation u_j(t) (transmission error minus the run-out and thickness terms)
//! the half-mesh deflection is d_j = v_j . q - u_j(t) and the force k_j d_j + c_j d_j'.
//! `Excitation` holds every term per half mesh (the model holds it by value) and evaluates
//! them at any t: every integrator and the static solution read the excitation from here
//! (`GearModel::mesh_excitation` and `GearModel::excitation_force` are its public face).

use serde::Serialize;

use crate::config::GearboxConfig;
use crate::geometry::Geometry;
use crate::layout::MeshKind;

/// ISO 1328-1 default amplitudes of one accuracy grade for a gearbox (docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Iso1328Preset {
    /// The grade (4..8).
    pub grade: u8,
    /// Single pitch tolerance f_pt at the pin circle (d = 2 r_c), m: the pinhole position error
    /// (tangential and radial) of planet 1.
    pub pin_position_m: f64,
    /// Run-out tolerance F_r = 0.8 F_p of the sun, m (eccentricity F_r / 2).
    pub sun_runout_m: f64,
    /// Run-out tolerance F_r of a planet, m (planet 1 gets eccentricity F_r / 2).
    pub planet_runout_m: f64,
    /// Run-out tolerance F_r of the ring, m.
    pub ring_runout_m: f64,
    /// Line-of-action offset of planet 1's flanks from a tooth-thickness mismatch of one planet
    /// single pitch tolerance, f_pt(d_p) cos(alpha_n) / 2, in m (both of its meshes).
    pub tooth_thickness_m: f64,
}

/// Grade-5 single pitch tolerance f_pt in um (ISO 1328-1:1995, d and m_n in mm).
fn f_pt5_um(d_mm: f64, m_mm: f64) -> f64 {
    0.3 * (m_mm + 0.4 * d_mm.sqrt()) + 4.0
}

/// Grade-5 total cumulative pitch tolerance F_p in um (ISO 1328-1:1995).
fn f_p5_um(d_mm: f64, m_mm: f64) -> f64 {
    0.3 * m_mm + 1.25 * d_mm.sqrt() + 7.0
}

/// The ISO 1328-1 preset of `grade` for the gearbox `c`: the grade-5 formulas times
/// 2^((grade - 5) / 2), unrounded, with the actual reference diameters and normal module.
pub fn iso1328_preset(c: &GearboxConfig, grade: u8) -> Iso1328Preset {
    let g = Geometry::new(c);
    let step = 2f64.powf(0.5 * (grade as f64 - 5.0));
    let m = c.normal_module_m * 1e3;
    let d = |r: f64| 2.0 * r * 1e3;
    let um = 1e-6 * step;
    let runout = |r: f64| 0.8 * f_p5_um(d(r), m) * um;
    Iso1328Preset {
        grade,
        pin_position_m: f_pt5_um(d(g.carrier_radius_m), m) * um,
        sun_runout_m: runout(g.sun_pitch_radius_m),
        planet_runout_m: runout(g.planet_pitch_radius_m),
        ring_runout_m: runout(g.ring_pitch_radius_m),
        tooth_thickness_m: 0.5
            * f_pt5_um(d(g.planet_pitch_radius_m), m)
            * um
            * c.normal_pressure_angle_deg.to_radians().cos(),
    }
}

/// The error sources in effect: the explicit fields, with unset ones filled by the
/// `tolerance_grade` preset (planet 1 only for the per-planet values) or zero.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorSources {
    /// Tangential pin position error per planet, m.
    pub pin_tangential_m: Vec<f64>,
    /// Radial pin position error per planet, m.
    pub pin_radial_m: Vec<f64>,
    /// Sun eccentricity (amplitude m, phase rad).
    pub sun: (f64, f64),
    /// Eccentricity of each planet (amplitude m, phase rad from its xi axis).
    pub planets: Vec<(f64, f64)>,
    /// Ring eccentricity (amplitude m, phase rad).
    pub ring: (f64, f64),
    /// Carrier pin-circle eccentricity (amplitude m, phase rad).
    pub carrier: (f64, f64),
    /// Tooth-thickness offset of each planet's sun-planet mesh along the line of action, m.
    pub thickness_sp_m: Vec<f64>,
    /// Tooth-thickness offset of each planet's ring-planet mesh, m.
    pub thickness_rp_m: Vec<f64>,
    /// The preset used, if any.
    pub preset: Option<Iso1328Preset>,
}

impl ErrorSources {
    /// Resolve the configuration (validated) into the sources in effect.
    pub fn resolve(c: &GearboxConfig) -> Self {
        let n = c.planet_count;
        let preset = c.tolerance_grade.map(|g| iso1328_preset(c, g));
        let first = |v: f64| -> Vec<f64> { (0..n).map(|i| if i == 0 { v } else { 0.0 }).collect() };
        let list = |given: &Vec<f64>, pre: Option<f64>| -> Vec<f64> {
            if !given.is_empty() {
                given.clone()
            } else {
                first(pre.unwrap_or(0.0))
            }
        };
        let p = preset.as_ref();
        let ecc_amp = list(&c.planet_eccentricity_m, p.map(|p| 0.5 * p.planet_runout_m));
        let planets = (0..n)
            .map(|i| {
                (
                    ecc_amp[i],
                    c.planet_eccentricity_phase_rad
                        .get(i)
                        .copied()
                        .unwrap_or(0.0),
                )
            })
            .collect();
        let scalar = |given: Option<f64>, pre: Option<f64>| given.or(pre).unwrap_or(0.0);
        ErrorSources {
            pin_tangential_m: list(&c.planet_position_error_m, p.map(|p| p.pin_position_m)),
            pin_radial_m: list(
                &c.planet_radial_position_error_m,
                p.map(|p| p.pin_position_m),
            ),
            sun: (
                scalar(c.sun_eccentricity_m, p.map(|p| 0.5 * p.sun_runout_m)),
                c.sun_eccentricity_phase_rad,
            ),
            planets,
            ring: (
                scalar(c.ring_eccentricity_m, p.map(|p| 0.5 * p.ring_runout_m)),
                c.ring_eccentricity_phase_rad,
            ),
            carrier: (
                scalar(c.carrier_eccentricity_m, None),
                c.carrier_eccentricity_phase_rad,
            ),
            thickness_sp_m: list(
                &c.tooth_thickness_error_sun_planet_m,
                p.map(|p| p.tooth_thickness_m),
            ),
            thickness_rp_m: list(
                &c.tooth_thickness_error_ring_planet_m,
                p.map(|p| p.tooth_thickness_m),
            ),
            preset,
        }
    }

    /// Constant offsets (radial, tangential) of planet `n`'s bearing springs at angle `psi`, m:
    /// the pin errors plus the carrier eccentricity's projection.
    pub(crate) fn bearing_offsets(&self, n: usize, psi: f64) -> (f64, f64) {
        let (ec, phc) = self.carrier;
        (
            self.pin_radial_m[n] + ec * (phc - psi).cos(),
            self.pin_tangential_m[n] + ec * (phc - psi).sin(),
        )
    }

    /// Whether any member eccentricity (a time-varying excitation) is non-zero.
    pub fn has_runout(&self) -> bool {
        self.sun.0 != 0.0 || self.ring.0 != 0.0 || self.planets.iter().any(|p| p.0 != 0.0)
    }
}

/// Index of the run-out frequencies in [`Excitation::freq_rad_s`].
pub(crate) const SUN: usize = 0;
pub(crate) const PLANET: usize = 1;
pub(crate) const RING: usize = 2;

/// The mesh excitation of one model, precomputed per half mesh (mesh-index order): the
/// transmission-error coefficients of eqs. 21-22 and the terms of the error sources.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Excitation {
    /// Mesh frequency w in rad/s (the transmission errors' fundamental).
    pub mesh_frequency_rad_s: f64,
    /// Per half mesh: transmission-error coefficients (A_l, B_l), l = 1, 2, ..., in m.
    pub te: Vec<Vec<(f64, f64)>>,
    /// Some member eccentricity is non-zero (else the run-out terms are skipped).
    pub runout: bool,
    /// Carrier-frame rotation speed of the sun, planets and ring, rad/s.
    pub freq_rad_s: [f64; 3],
    /// Per half mesh: (frequency index, A, B) of the central member's and the planet's run-out,
    /// u += A cos(w t) + B sin(w t), m.
    pub terms: Vec<[(usize, f64, f64); 2]>,
    /// Per half mesh: the tooth-thickness advance Delta along the line of action, m (d gains it).
    pub thickness_m: Vec<f64>,
}

impl Excitation {
    /// Build from the transmission errors `te` (per half mesh, mesh frequency `w_mesh` in
    /// rad/s), the sources and the assembled meshes: `mesh_xy[j]` holds the in-plane
    /// mesh-vector entries (central x, y; planet xi, eta), `planet[j]` the planet index and
    /// `ring[j]` whether it is a ring-planet mesh.
    pub(crate) fn new(
        c: &GearboxConfig,
        (w_mesh, te): (f64, Vec<Vec<(f64, f64)>>),
        src: &ErrorSources,
        mesh_xy: &[[f64; 4]],
        planet: &[usize],
        ring: &[bool],
    ) -> Self {
        let oc = c.carrier_speed_rad_s();
        let freq_rad_s = [
            c.ring_teeth as f64 / c.sun_teeth as f64 * oc,
            -(c.ring_teeth as f64) / c.planet_teeth as f64 * oc,
            -oc,
        ];
        // g . E [cos(phi + w t), sin(phi + w t)] = A' cos(w t) + B' sin(w t) with
        // A' = E (g_x cos phi + g_y sin phi), B' = E (g_y cos phi - g_x sin phi); u = -g . e.
        let term = |gx: f64, gy: f64, (e, ph): (f64, f64)| {
            let (s, co) = ph.sin_cos();
            (-e * (gx * co + gy * s), -e * (gy * co - gx * s))
        };
        let mut terms = Vec::with_capacity(mesh_xy.len());
        let mut thickness_m = Vec::with_capacity(mesh_xy.len());
        for (j, g) in mesh_xy.iter().enumerate() {
            let (k, member) = if ring[j] {
                (RING, src.ring)
            } else {
                (SUN, src.sun)
            };
            let (a0, b0) = term(g[0], g[1], member);
            let (a1, b1) = term(g[2], g[3], src.planets[planet[j]]);
            terms.push([(k, a0, b0), (PLANET, a1, b1)]);
            thickness_m.push(if ring[j] {
                src.thickness_rp_m[planet[j]]
            } else {
                src.thickness_sp_m[planet[j]]
            });
        }
        Excitation {
            mesh_frequency_rad_s: w_mesh,
            te,
            runout: src.has_runout(),
            freq_rad_s,
            terms,
            thickness_m,
        }
    }

    /// Highest harmonic order in any transmission error.
    pub(crate) fn harmonics(&self) -> usize {
        self.te.iter().map(|t| t.len()).max().unwrap_or(0)
    }

    /// Transmission error of mesh `j` (m) and its time derivative (m/s) at the instant of `cs`,
    /// the cos(l w t), sin(l w t) of [`harmonic_table`].
    #[inline]
    pub(crate) fn te(&self, j: usize, cs: &[(f64, f64)]) -> (f64, f64) {
        let w = self.mesh_frequency_rad_s;
        let mut e = 0.0;
        let mut de = 0.0;
        for (l, (&(a, b), &(co, si))) in self.te[j].iter().zip(cs.iter()).enumerate() {
            let lw = (l + 1) as f64 * w;
            e += a * co + b * si;
            de += lw * (-a * si + b * co);
        }
        (e, de)
    }

    /// Transmission error plus run-out of mesh `j` and its rate (m, m/s) at the instant of `cs`
    /// ([`harmonic_table`]) and `ce` ([`Self::table`]; unused without run-out): the e_j the
    /// mesh deflection v_j . q - e_j + Delta_j subtracts, without the thickness term.
    #[inline]
    pub(crate) fn error_at(&self, j: usize, cs: &[(f64, f64)], ce: &[(f64, f64); 3]) -> (f64, f64) {
        let (mut e, mut de) = self.te(j, cs);
        if self.runout {
            let (u, du) = self.runout_at(j, ce);
            e += u;
            de += du;
        }
        (e, de)
    }

    /// Mesh excitation u_j(t) in m and its rate u_j'(t) in m/s of every half mesh: transmission
    /// error minus the run-out and tooth-thickness terms (d_j = v_j . q - u_j(t)); `with_te =
    /// false` leaves the transmission error out (the static solution's error-only excitation).
    pub(crate) fn at(&self, t: f64, with_te: bool, u: &mut [f64], du: &mut [f64]) {
        let mut cs = vec![(0.0, 0.0); self.harmonics()];
        harmonic_table(self.mesh_frequency_rad_s, t, &mut cs);
        let ce = self.table(t);
        for j in 0..self.te.len() {
            let (mut e, mut de) = if with_te { self.te(j, &cs) } else { (0.0, 0.0) };
            if self.runout {
                let (a, b) = self.runout_at(j, &ce);
                e += a;
                de += b;
            }
            u[j] = e - self.thickness_m[j];
            du[j] = de;
        }
    }

    /// cos(w t), sin(w t) of the three run-out frequencies.
    #[inline]
    pub(crate) fn table(&self, t: f64) -> [(f64, f64); 3] {
        let mut out = [(0.0, 0.0); 3];
        for (o, w) in out.iter_mut().zip(self.freq_rad_s) {
            let (s, c) = (w * t).sin_cos();
            *o = (c, s);
        }
        out
    }

    /// Run-out part of u_j and its rate at the instant of `cs` (from [`Self::table`]).
    #[inline]
    pub(crate) fn runout_at(&self, j: usize, cs: &[(f64, f64); 3]) -> (f64, f64) {
        let mut u = 0.0;
        let mut du = 0.0;
        for &(k, a, b) in &self.terms[j] {
            let (co, si) = cs[k];
            let w = self.freq_rad_s[k];
            u += a * co + b * si;
            du += w * (-a * si + b * co);
        }
        (u, du)
    }

    /// The largest |u| the error sources can give on any mesh, m (divergence scale).
    pub(crate) fn scale_m(&self) -> f64 {
        self.terms
            .iter()
            .zip(&self.thickness_m)
            .map(|(t, d)| t.iter().map(|(_, a, b)| a.abs() + b.abs()).sum::<f64>() + d.abs())
            .fold(0.0, f64::max)
    }

    /// The largest sum of |A_l| + |B_l| of the transmission error over the meshes, m
    /// (divergence scale).
    pub(crate) fn te_scale_m(&self) -> f64 {
        self.te
            .iter()
            .map(|t| t.iter().map(|(a, b)| a.abs() + b.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// Every sinusoidal mesh excitation as (frequency in rad/s, (A_j, B_j) per half mesh in m),
    /// with e_j(t) = A_j cos(w t) + B_j sin(w t) entering as d_j = v_j . q - e_j: the
    /// transmission-error harmonics l w_mesh (eqs. 21-22), then the run-out of the sun, planets
    /// and ring at their carrier-frame speeds. All-zero entries are left out.
    pub(crate) fn sinusoids(&self) -> Vec<(f64, Vec<(f64, f64)>)> {
        let nm = self.te.len();
        let mut out = Vec::new();
        for l in 0..self.harmonics() {
            let amps: Vec<(f64, f64)> = self
                .te
                .iter()
                .map(|te| te.get(l).copied().unwrap_or((0.0, 0.0)))
                .collect();
            if amps.iter().any(|&(a, b)| a != 0.0 || b != 0.0) {
                out.push(((l + 1) as f64 * self.mesh_frequency_rad_s, amps));
            }
        }
        if self.runout {
            for (kf, &w) in self.freq_rad_s.iter().enumerate() {
                let mut amps = vec![(0.0, 0.0); nm];
                for (j, terms) in self.terms.iter().enumerate() {
                    for &(k, a, b) in terms {
                        if k == kf {
                            amps[j].0 += a;
                            amps[j].1 += b;
                        }
                    }
                }
                if w != 0.0 && amps.iter().any(|&(a, b)| a != 0.0 || b != 0.0) {
                    out.push((w, amps));
                }
            }
        }
        out
    }
}

/// Phase of harmonic `l` of one half mesh's transmission error (eq. 21 with eq. 22's f(q) = l
/// gamma on the right half): phi_sp - l Z_s psi + l gamma (sun-planet) and phi_rp + l theta_rs +
/// l Z_r psi + l gamma (ring-planet). With `l = 1` and `phase0 = 0` it is the mesh's position in
/// its tooth-mesh cycle (the stiffness wave's offset).
pub(crate) fn te_phase(
    kind: MeshKind,
    c: &GearboxConfig,
    l: f64,
    phase0: f64,
    psi: f64,
    stag: f64,
) -> f64 {
    match kind {
        MeshKind::SunPlanet => phase0 - l * c.sun_teeth as f64 * psi + l * stag,
        MeshKind::RingPlanet => {
            phase0 + l * c.te_sun_ring_phase_rad + l * c.ring_teeth as f64 * psi + l * stag
        }
    }
}

/// Eqs. 21-22: the transmission-error coefficients (A_l, B_l) = (a cos phi_l, -a sin phi_l) of one
/// half mesh, e(t) = sum_l A_l cos(l w t) + B_l sin(l w t).
pub(crate) fn transmission_errors(
    c: &GearboxConfig,
    kind: MeshKind,
    psi: f64,
    stag: f64,
) -> Vec<(f64, f64)> {
    let (amps, phase0) = match kind {
        MeshKind::SunPlanet => (&c.te_sun_planet_m, c.te_sun_planet_phase_rad),
        MeshKind::RingPlanet => (&c.te_ring_planet_m, c.te_ring_planet_phase_rad),
    };
    amps.iter()
        .enumerate()
        .map(|(l, &a)| {
            let ph = te_phase(kind, c, (l + 1) as f64, phase0, psi, stag);
            (a * ph.cos(), -a * ph.sin())
        })
        .collect()
}

/// cos(l w t), sin(l w t) for l = 1..=n by the angle-addition recurrence.
#[inline]
pub(crate) fn harmonic_table(w: f64, t: f64, out: &mut [(f64, f64)]) {
    if out.is_empty() {
        return;
    }
    let (s1, c1) = (w * t).sin_cos();
    let (mut c, mut s) = (c1, s1);
    for o in out.iter_mut() {
        *o = (c, s);
        let cn = c * c1 - s * s1;
        s = s * c1 + c * s1;
        c = cn;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grade_steps_by_sqrt_two() {
        let c = GearboxConfig::default();
        let p5 = iso1328_preset(&c, 5);
        let p7 = iso1328_preset(&c, 7);
        assert!((p7.sun_runout_m / p5.sun_runout_m - 2.0).abs() < 1e-12);
        // Hand value, grade 5, sun d = 364.4 mm, m_n = 16 mm:
        // F_p = 4.8 + 1.25 sqrt(364.4) + 7 = 35.66 um, F_r = 0.8 F_p = 28.5 um.
        assert!((p5.sun_runout_m - 28.53e-6).abs() < 0.05e-6, "{p5:?}");
    }

    #[test]
    fn explicit_fields_override_the_preset() {
        let c = GearboxConfig {
            tolerance_grade: Some(6),
            sun_eccentricity_m: Some(0.0),
            planet_position_error_m: vec![0.0, 1e-5, 0.0],
            ..Default::default()
        };
        let s = ErrorSources::resolve(&c);
        assert_eq!(s.sun.0, 0.0);
        assert_eq!(s.pin_tangential_m, vec![0.0, 1e-5, 0.0]);
        let p = s.preset.unwrap();
        assert_eq!(s.ring.0, 0.5 * p.ring_runout_m);
        assert_eq!(s.pin_radial_m, vec![p.pin_position_m, 0.0, 0.0]);
        assert_eq!(s.thickness_sp_m[0], p.tooth_thickness_m);
        let none = ErrorSources::resolve(&GearboxConfig::default());
        assert!(!none.has_runout() && none.preset.is_none());
        assert!(none.thickness_rp_m.iter().all(|x| *x == 0.0));
    }
}
