//! The two-mass torsional drivetrain of a controlled run (issue 19), in ElastoDyn's conventions
//! (`DrTrDOF`, `GenDOF`; docs/model.md "Drivetrain"): the rotor (blades and hub, inertia `J_r`)
//! on the low-speed shaft, the torsional spring `K` (`DTTorSpr`) and damper `C` (`DTTorDmp`)
//! of the shaft and gearbox referred to the low-speed side, and the generator (inertia `J_g`
//! about the high-speed shaft) referred through the gearbox ratio `N`:
//!
//! ```text
//! q = theta_r - theta_g                       (drivetrain twist, ElastoDyn q_DrTr, rad)
//! J_r  dw_r/dt = T_aero - K q - C (w_r - w_g)
//! J_gL dw_g/dt = K q + C (w_r - w_g) - T_gL    (free generator, GenDOF)
//!      dw_g/dt = 0                              (generator held at its speed, fixed speed)
//! J_gL = N^2 J_g / eta^s,  T_gL = N T_gen / eta^s,  s = sign of the previous shaft torque
//! ```
//!
//! with `w_r` the rotor and `w_g` the generator speed referred to the low-speed shaft (the
//! generator turns at `N w_g`), `eta` ElastoDyn's `GBoxEff` applied as its `GBoxEffFac`
//! (divided when the shaft drives the generator, multiplied when it motors). The shaft torque
//! (OpenFAST `RotTorq` = `LSShftTq`) is `K q + C (w_r - w_g)`.
//!
//! Integration: over one aero step the aerodynamic and generator torques are held (they are
//! sampled once per step, as the rigid model holds them) and the linear system is advanced by its
//! exact propagator `exp(A dt)` (computed once per run by scaling and squaring), so the torsional
//! mode is integrated without numerical damping or a stability limit at any `dt`.

use crate::Drivetrain;

/// Closed-form torsional modes of a two-mass drivetrain (rigid blades).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TorsionalModes {
    /// Free-free mode (generator free), undamped natural frequency, Hz.
    pub free_free_hz: f64,
    /// Damping ratio of the free-free mode, -.
    pub free_free_damping_ratio: f64,
    /// Generator-locked mode (rotor on the spring), undamped natural frequency, Hz.
    pub locked_hz: f64,
    /// Damping ratio of the generator-locked mode, -.
    pub locked_damping_ratio: f64,
}

impl Drivetrain {
    /// Generator inertia referred to the low-speed shaft, `N^2 J_g`, kg m^2.
    pub fn generator_lss_inertia_kg_m2(&self) -> f64 {
        self.gearbox_ratio.powi(2) * self.generator_inertia_kg_m2
    }

    /// The two-mass modes `sqrt(K / mu) / 2 pi`, `zeta = C / (2 sqrt(K mu))` with
    /// `mu = J_r N^2 J_g / (J_r + N^2 J_g)` (free-free) or `mu = J_r` (generator locked); `None`
    /// for a rigid shaft.
    pub fn torsional_modes(&self) -> Option<TorsionalModes> {
        let k = self.torsional_stiffness_n_m_per_rad?;
        let c = self.torsional_damping_n_m_s_per_rad;
        let (jr, jg) = (self.rotor_inertia_kg_m2, self.generator_lss_inertia_kg_m2());
        let mode = |mu: f64| {
            (
                (k / mu).sqrt() / (2.0 * std::f64::consts::PI),
                c / (2.0 * (k * mu).sqrt()),
            )
        };
        let (ff, zf) = mode(jr * jg / (jr + jg));
        let (lk, zl) = mode(jr);
        Some(TorsionalModes {
            free_free_hz: ff,
            free_free_damping_ratio: zf,
            locked_hz: lk,
            locked_damping_ratio: zl,
        })
    }
}

/// Number of states of the propagated system: `[psi_r, q, w_r, w_g, T_aero, T_gL]`.
const NS: usize = 6;
type Mat = [[f64; NS]; NS];

/// State and propagators of the two-mass drivetrain during a run.
#[derive(Debug, Clone)]
pub(crate) struct TwoMass {
    /// Rotor azimuth (blade 1), rad (unwrapped).
    pub psi_rad: f64,
    /// Twist `q = theta_r - theta_g`, rad.
    pub twist_rad: f64,
    /// Rotor speed, rad/s.
    pub rotor_rad_s: f64,
    /// Generator speed referred to the low-speed shaft, rad/s.
    pub generator_rad_s: f64,
    /// Sign of the previous shaft torque (ElastoDyn's `SgnPrvLSTQ`), +1 or -1.
    pub sign: f64,
    k: f64,
    c: f64,
    eta: f64,
    ratio: f64,
    /// Propagators for `s = +1` and `s = -1`.
    prop: [Mat; 2],
}

impl TwoMass {
    /// A drivetrain of spring `k` at rest at speed `omega_rad_s` and azimuth `psi_rad`, stepped
    /// at `dt_s`; `generator_free`: the generator is a degree of freedom (else held at speed).
    pub(crate) fn new(
        d: &Drivetrain,
        k: f64,
        generator_free: bool,
        omega_rad_s: f64,
        psi_rad: f64,
        dt_s: f64,
    ) -> TwoMass {
        let c = d.torsional_damping_n_m_s_per_rad;
        let eta = d.gearbox_efficiency;
        let build = |s: f64| {
            let mut a = [[0.0; NS]; NS];
            let jr = d.rotor_inertia_kg_m2;
            a[0][2] = 1.0;
            a[1][2] = 1.0;
            a[1][3] = -1.0;
            a[2][1] = -k / jr;
            a[2][2] = -c / jr;
            a[2][3] = c / jr;
            a[2][4] = 1.0 / jr;
            if generator_free {
                let jg = d.generator_lss_inertia_kg_m2() / eta.powf(s);
                a[3][1] = k / jg;
                a[3][2] = c / jg;
                a[3][3] = -c / jg;
                a[3][5] = -1.0 / jg;
            }
            for row in a.iter_mut() {
                for x in row.iter_mut() {
                    *x *= dt_s;
                }
            }
            expm(&a)
        };
        TwoMass {
            psi_rad,
            twist_rad: 0.0,
            rotor_rad_s: omega_rad_s,
            generator_rad_s: omega_rad_s,
            sign: 1.0,
            k,
            c,
            eta,
            ratio: d.gearbox_ratio,
            prop: [build(1.0), build(-1.0)],
        }
    }

    /// Shaft torque `K q + C (w_r - w_g)` (OpenFAST `RotTorq`, `LSShftTq`), N m.
    pub(crate) fn shaft_torque_n_m(&self) -> f64 {
        self.k * self.twist_rad + self.c * (self.rotor_rad_s - self.generator_rad_s)
    }

    /// Set the twist that carries `torque_n_m` statically (the run's start), and its sign.
    pub(crate) fn preload(&mut self, torque_n_m: f64) {
        self.twist_rad = torque_n_m / self.k;
        self.sign = if torque_n_m < 0.0 { -1.0 } else { 1.0 };
    }

    /// `eta^-s`: the factor on the generator side's torque and inertia referred to the LSS.
    pub(crate) fn efficiency_factor(&self) -> f64 {
        if self.sign > 0.0 {
            1.0 / self.eta
        } else {
            self.eta
        }
    }

    /// Generator torque on the high-speed shaft that the shaft torque holds when the generator is
    /// held at its speed (fixed speed), N m.
    pub(crate) fn reaction_generator_torque_n_m(&self) -> f64 {
        self.shaft_torque_n_m() / (self.ratio * self.efficiency_factor())
    }

    /// Advance one step with the aerodynamic torque `t_aero_n_m` and the generator torque
    /// `t_gen_n_m` (high-speed shaft) held; returns the new rotor speed, rad/s.
    pub(crate) fn step(&mut self, t_aero_n_m: f64, t_gen_n_m: f64) -> f64 {
        let f = self.efficiency_factor();
        let e = &self.prop[if self.sign > 0.0 { 0 } else { 1 }];
        let x = [
            0.0,
            self.twist_rad,
            self.rotor_rad_s,
            self.generator_rad_s,
            t_aero_n_m,
            self.ratio * t_gen_n_m * f,
        ];
        let row = |i: usize| (0..NS).map(|j| e[i][j] * x[j]).sum::<f64>();
        self.psi_rad += row(0);
        self.twist_rad = row(1);
        self.rotor_rad_s = row(2);
        self.generator_rad_s = row(3);
        let shaft = self.shaft_torque_n_m();
        if shaft != 0.0 {
            self.sign = shaft.signum();
        }
        self.rotor_rad_s
    }
}

/// `exp(a)` of a small matrix by scaling and squaring with a Taylor series (the norm is scaled
/// below 1/2, where 20 terms leave a relative truncation below 1e-25).
fn expm(a: &Mat) -> Mat {
    let norm = a
        .iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut s = 0;
    while norm / 2f64.powi(s) > 0.5 && s < 60 {
        s += 1;
    }
    let scale = 2f64.powi(-s);
    let mut m = [[0.0; NS]; NS];
    for (i, row) in a.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            m[i][j] = x * scale;
        }
    }
    let mut sum = identity();
    let mut term = identity();
    for n in 1..=20 {
        term = mul(&term, &m);
        for row in term.iter_mut() {
            for x in row.iter_mut() {
                *x /= n as f64;
            }
        }
        for i in 0..NS {
            for j in 0..NS {
                sum[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..s {
        sum = mul(&sum, &sum);
    }
    sum
}

fn identity() -> Mat {
    let mut m = [[0.0; NS]; NS];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut m = [[0.0; NS]; NS];
    for i in 0..NS {
        for j in 0..NS {
            m[i][j] = (0..NS).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nrel() -> Drivetrain {
        let mut d = Drivetrain::nrel5mw();
        d.torsional_stiffness_n_m_per_rad = Some(8.67637e8);
        d.torsional_damping_n_m_s_per_rad = 6.215e6;
        d
    }

    #[test]
    fn expm_of_a_rotation_generator_is_cos_sin() {
        // exp([[0, w], [-w, 0]] t) = [[cos, sin], [-sin, cos]]: closed form, to 1e-13
        let mut a = [[0.0; NS]; NS];
        a[0][1] = 3.0;
        a[1][0] = -3.0;
        let e = expm(&a);
        assert!((e[0][0] - 3f64.cos()).abs() < 1e-13);
        assert!((e[0][1] - 3f64.sin()).abs() < 1e-13);
        assert!((e[5][5] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn free_decay_matches_the_damped_closed_form() {
        // twist released from q0 with both masses at rest and no torques: the relative motion is
        // q(t) = q0 e^(-zeta wn t) (cos wd t + zeta/sqrt(1-zeta^2) sin wd t), to 1e-9 relative
        let d = nrel();
        let m = d.torsional_modes().unwrap();
        let dt = 0.02;
        let mut s = TwoMass::new(&d, 8.67637e8, true, 0.0, 0.0, dt);
        let q0 = 1e-3;
        s.twist_rad = q0;
        let wn = 2.0 * std::f64::consts::PI * m.free_free_hz;
        let z = m.free_free_damping_ratio;
        let wd = wn * (1.0 - z * z).sqrt();
        for k in 1..=200 {
            s.step(0.0, 0.0);
            let t = k as f64 * dt;
            let exact = q0
                * (-z * wn * t).exp()
                * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin());
            assert!(
                (s.twist_rad - exact).abs() < 1e-9 * q0,
                "{k}: {} {exact}",
                s.twist_rad
            );
        }
        // the centre of inertia stays at rest (no external torque)
        let jr = d.rotor_inertia_kg_m2;
        let jg = d.generator_lss_inertia_kg_m2();
        let p = jr * s.rotor_rad_s + jg * s.generator_rad_s;
        assert!(p.abs() < 1e-9 * jr * q0 * wn);
    }
}
