//! The RK4 stability limit of a gear model: the largest step with |R(lambda h)| <= 1 over the
//! eigenvalues lambda of the damped first-order form of paper eq. 17, and the cheap bound a
//! user step is checked against.
//!
//! The step comes from the eigenvalues lambda of the damped first-order system [[0, I], [-M^-1 K,
//! -M^-1 C]]: h_limit is the smallest over lambda of the largest h with |R(lambda h)| <= 1, R(z)
//! = 1 + z + z^2/2 + z^3/6 + z^4/24 (support damping C = 0.002 s K puts eigenvalues far off the
//! imaginary axis, so the undamped frequencies alone would not do). When the Schur decomposition
//! does not converge the limit falls back to a bound that always answers: R_min / rho, rho =
//! sqrt(|K~|_inf) + |C~|_inf >= |lambda| (Gershgorin on the balanced first-order matrix) and
//! R_min the radius of the largest left half-disc inside the RK4 stability region. A user step
//! is never checked against the eigenvalues: it is refused only above 2 sqrt(2) / omega_d
//! (omega_d^2 = max K_ii / m_i, a Rayleigh quotient, so the fastest undamped mode is surely
//! unstable there; [`step_upper_bound`]).

use nalgebra::{DMatrix, Schur};
use serde::Serialize;

use crate::GearError;
use crate::model::GearModel;

/// RK4 stability limit of a model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepLimit {
    /// Largest stable RK4 step in s.
    pub limit_s: f64,
    /// Largest |lambda| of the damped first-order system in 1/s.
    pub max_abs_eigenvalue: f64,
    /// The eigenvalue that sets the limit (real, imaginary parts in 1/s); with the norm bound,
    /// (-rho, 0).
    pub critical_eigenvalue: (f64, f64),
    /// How the limit was found.
    pub method: LimitMethod,
}

/// How a [`StepLimit`] was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimitMethod {
    /// From the eigenvalues of the damped first-order system (Schur decomposition).
    Eigenvalues,
    /// The Schur decomposition did not converge: the conservative bound R_min / rho (module docs).
    NormBound,
}

fn rk4_amp(re: f64, im: f64) -> f64 {
    // |1 + z + z^2/2 + z^3/6 + z^4/24| by Horner in complex arithmetic.
    let (mut pr, mut pi) = (1.0 / 24.0, 0.0);
    for c in [1.0 / 6.0, 0.5, 1.0, 1.0] {
        let nr = pr * re - pi * im + c;
        let ni = pr * im + pi * re;
        pr = nr;
        pi = ni;
    }
    (pr * pr + pi * pi).sqrt()
}

/// Largest s with |R(s d)| <= 1 on [0, s] for the unit direction d = (dr, di), Re d <= 0.
fn rk4_radius(dr: f64, di: f64) -> f64 {
    let ds = 1e-3;
    let mut s = ds;
    while s < 4.0 {
        if rk4_amp(s * dr, s * di) > 1.0 {
            break;
        }
        s += ds;
    }
    let (mut lo, mut hi) = (s - ds, s);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if rk4_amp(mid * dr, mid * di) > 1.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

/// Compute the RK4 stability limit from the damped first-order eigenvalues.
pub fn stability_limit(model: &GearModel) -> Result<StepLimit, GearError> {
    let n = model.dofs();
    // With a stiffness wave the stiffest instant sets the limit (all meshes at their peak).
    let k = model.stiffness_matrix_scaled(model.peak_stiffness_factor());
    let mut c = model.damping_matrix();
    if model.gyro.is_some() {
        c += model.gyroscopic_matrix();
    }
    let isq: Vec<f64> = model.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -k[(i, j)] * isq[i] * isq[j];
            a[(n + i, n + j)] = -c[(i, j)] * isq[i] * isq[j];
        }
    }
    let rho = eigenvalue_bound(&a, n);
    // 10 000 QR sweeps: about 100 per eigenvalue pair, far above what a converging case needs
    // (a non-converging one used to spin through 1e6 before failing).
    let Some(schur) = Schur::try_new(a, 1e-14, 10_000) else {
        // Not converged (seen with K_s = K_p = 1e6, K_c = 1e10 N/m): the bound always answers.
        return Ok(StepLimit {
            limit_s: half_disc_radius() / rho,
            max_abs_eigenvalue: rho,
            critical_eigenvalue: (-rho, 0.0),
            method: LimitMethod::NormBound,
        });
    };
    let eig = schur.complex_eigenvalues();
    let amax = eig.iter().fold(0.0f64, |m, z| m.max(z.norm()));
    let mut best = (f64::INFINITY, (0.0, 0.0));
    for z in eig.iter() {
        let r = z.norm();
        if r <= 1e-7 * amax {
            continue; // the rigid-body pair (exactly zero in theory)
        }
        let mut re = z.re;
        if re > 1e-9 * amax {
            return Err(GearError::Unstable { re: z.re, im: z.im });
        }
        if re > 0.0 {
            re = 0.0;
        }
        let h = rk4_radius(re / r, z.im / r) / r;
        if h < best.0 {
            best = (h, (z.re, z.im));
        }
    }
    Ok(StepLimit {
        limit_s: best.0,
        max_abs_eigenvalue: amax,
        critical_eigenvalue: best.1,
        method: LimitMethod::Eigenvalues,
    })
}

/// Gershgorin bound on |lambda| of A = [[0, I], [-K~, -C~]] after the similarity D A D^-1 with
/// D = diag(I, I / w), w = sqrt(|K~|_inf): every row sum is then at most w + |C~|_inf, so
/// |lambda| <= sqrt(|K~|_inf) + |C~|_inf (unscaled, the bound would be |K~|, a square too big).
fn eigenvalue_bound(a: &DMatrix<f64>, n: usize) -> f64 {
    let row_sum = |i: usize, j0: usize| (j0..j0 + n).map(|j| a[(i, j)].abs()).sum::<f64>();
    let kn = (n..2 * n).map(|i| row_sum(i, 0)).fold(0.0f64, f64::max);
    let cn = (n..2 * n).map(|i| row_sum(i, n)).fold(0.0f64, f64::max);
    kn.sqrt() + cn
}

/// Radius of the largest half-disc {|z| <= R, Re z <= 0} inside the RK4 stability region: the
/// smallest boundary radius over the directions of the left half-plane (about 2.6).
fn half_disc_radius() -> f64 {
    (0..=90)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_2 * (1.0 + k as f64 / 90.0);
            rk4_radius(a.cos().min(0.0), a.sin())
        })
        .fold(f64::INFINITY, f64::min)
        * 0.99 // the sampled minimum between directions is within 1 %
}

/// 2 sqrt(2) / omega_d with omega_d^2 = max_i K_ii / m_i (peak mesh stiffness): above this step
/// the fastest undamped mode is unstable under RK4 (omega_max >= omega_d by the Rayleigh
/// quotient of the unit vectors). Diagonal only: always answers, costs nothing.
pub fn step_upper_bound(model: &GearModel) -> f64 {
    let mut kd = model.diag_k.clone();
    for s in &model.springs {
        for j in 0..s.len {
            kd[s.idx[j]] += s.k * s.coef[j] * s.coef[j];
        }
    }
    let peak = model.peak_stiffness_factor();
    for mesh in &model.meshes {
        let s = &mesh.spring;
        for j in 0..s.len {
            kd[s.idx[j]] += peak * s.k * s.coef[j] * s.coef[j];
        }
    }
    let w2 = kd
        .iter()
        .zip(&model.mass)
        .map(|(k, m)| k / m)
        .fold(0.0f64, f64::max);
    2.0 * std::f64::consts::SQRT_2 / w2.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_limits_match_the_stability_polynomial() {
        // Imaginary axis: 2 sqrt(2); negative real axis: 2.7853 (reference/gear.md 4.1).
        assert!((rk4_radius(0.0, 1.0) - 2.0 * 2f64.sqrt()).abs() < 1e-9);
        assert!((rk4_radius(-1.0, 0.0) - 2.785).abs() < 1e-3);
    }

    #[test]
    fn norm_bound_is_below_the_eigenvalue_limit() {
        // The fallback must be conservative wherever both answer.
        let m = GearModel::new(&crate::GearboxConfig::default()).unwrap();
        let lim = stability_limit(&m).unwrap();
        assert_eq!(lim.method, LimitMethod::Eigenvalues);
        let n = m.dofs();
        let k = m.stiffness_matrix();
        let c = m.damping_matrix();
        let (mut kn, mut cn): (f64, f64) = (0.0, 0.0);
        for i in 0..n {
            let isq = |j: usize| 1.0 / (m.mass[i] * m.mass[j]).sqrt();
            kn = kn.max((0..n).map(|j| k[(i, j)].abs() * isq(j)).sum());
            cn = cn.max((0..n).map(|j| c[(i, j)].abs() * isq(j)).sum());
        }
        let rho = kn.sqrt() + cn;
        eprintln!(
            "|lambda|max {:.4e}, bound {rho:.4e}",
            lim.max_abs_eigenvalue
        );
        assert!(rho >= lim.max_abs_eigenvalue);
        assert!(half_disc_radius() / rho < lim.limit_s);
        // The half-disc radius: below the real-axis (2.785) and imaginary-axis (2.828) limits.
        let r = half_disc_radius();
        assert!((2.0..2.785).contains(&r), "{r}");
    }
}
