//! Modal analysis of the mean-stiffness model and planet-phase classification (Lin & Parker 1999;
//! Eritenel & Parker 2009 for helical sets).
//!
//! Frequencies from the symmetric eigenproblem of M^-1/2 K M^-1/2 (gyroscopic terms neglected, so
//! the result holds at zero carrier speed), with the known rigid-body rotation deflated by a
//! Householder reflector so that it is exactly 0 Hz and the elastic spectrum is solved alone; the
//! condition number of that spectrum is reported, and a problem whose lowest frequency cannot be
//! resolved in double precision (stiffness or mass ratios near 1e290) is refused. Classification: with N equally spaced identical planets
//! the cyclic shift R (planet n -> n+1, central x-y rotated by 2 pi / N) commutes with K and M, so
//! each eigenspace splits into harmonic classes k (planet pattern e^{i k psi_n}): k = 0 rotational
//! (-axial), k = 1 or N-1 translational (-tilting), 2 <= k <= N-2 planet modes. A cluster of equal
//! frequencies is split by diagonalising the projector onto each class, so the multiplicity of a
//! mode is the dimension of its class within the eigenspace (1, 2 or N-3 in theory), not a count
//! of numerically equal values. With unequal spacing the same projectors (by planet order) give
//! the dominant class and its purity; the multiplicity is then the size of the numerical cluster.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use serde::Serialize;

use crate::GearError;
use crate::layout::Side;
use crate::model::GearModel;

/// Mode class by planet-phase pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeClass {
    /// The free rigid-body rotation of the paper's boundary condition (0 Hz).
    RigidBody,
    /// All planets move alike (k = 0); central members rotate and move axially.
    Rotational,
    /// Planet pattern k = +-1; central members translate in plane.
    Translational,
    /// 2 <= k <= N - 2; central members at rest.
    Planet,
}

/// One natural mode.
#[derive(Debug, Clone, Serialize)]
pub struct Mode {
    /// Natural frequency in Hz.
    pub frequency_hz: f64,
    /// Class by planet-phase pattern.
    pub class: ModeClass,
    /// Planet-phase harmonic k in 0..=N/2.
    pub harmonic: usize,
    /// Multiplicity of this class at this frequency.
    pub multiplicity: usize,
    /// Fraction of the mode's kinetic energy in its class (1 for exact cyclic symmetry).
    pub purity: f64,
    /// Mass-normalised mode shape (m or rad per sqrt(kg)).
    pub shape: Vec<f64>,
}

/// Largest relative error of the lowest elastic eigenvalue accepted by
/// [`GearModel::modal_analysis`] (n eps cond; 1e-4 keeps frequencies to 5e-5 relative, far
/// below the model's own uncertainty, and allows condition numbers up to about 1e10).
pub const MODAL_TOLERANCE: f64 = 1e-4;

/// Condition number lmax / lmin of an elastic spectrum of `n` DOFs and the bound n eps cond on
/// the relative error of its lowest eigenvalue (infinite when lmin is not positive).
fn conditioning(lmin: f64, lmax: f64, n: usize) -> (f64, f64) {
    let cond = if lmin > 0.0 && lmax.is_finite() {
        lmax / lmin
    } else {
        f64::INFINITY
    };
    (cond, n as f64 * f64::EPSILON * cond)
}

/// The natural modes with the conditioning of the eigenproblem they came from.
#[derive(Debug, Clone, Serialize)]
pub struct ModalAnalysis {
    /// Modes sorted by frequency, the rigid-body rotation first.
    pub modes: Vec<Mode>,
    /// Largest over smallest elastic eigenvalue of M^-1/2 K M^-1/2 (dimensionless).
    pub condition_number: f64,
    /// Bound on the lowest elastic eigenvalue's relative error, n eps cond (dimensionless).
    pub relative_error: f64,
}

impl GearModel {
    /// Apply the cyclic shift R to a mass-weighted vector u.
    fn cyclic_shift(&self, u: &[f64]) -> Vec<f64> {
        let lay = &self.layout;
        let n = lay.planets;
        let mut out = u.to_vec();
        let d = 2.0 * std::f64::consts::PI / n as f64;
        let (s, c) = d.sin_cos();
        let mut rot = |i: usize| {
            let (x, y) = (u[i], u[i + 1]);
            out[i] = c * x - s * y;
            out[i + 1] = s * x + c * y;
        };
        for side in Side::BOTH {
            rot(lay.sun(side));
            rot(lay.ring(side));
        }
        rot(lay.carrier());
        for p in 0..n {
            let to = (p + 1) % n;
            for side in Side::BOTH {
                for j in 0..4 {
                    out[lay.planet(to, side) + j] = u[lay.planet(p, side) + j];
                }
            }
        }
        out
    }

    /// Projector onto harmonic class k applied to u.
    fn project_class(&self, u: &[f64], k: usize) -> Vec<f64> {
        let n = self.layout.planets;
        let mut acc = vec![0.0; u.len()];
        let mut r = u.to_vec();
        for j in 0..n {
            let w = if k == 0 {
                1.0
            } else if 2 * k == n {
                if j % 2 == 0 { 1.0 } else { -1.0 }
            } else {
                2.0 * (2.0 * std::f64::consts::PI * (j * k) as f64 / n as f64).cos()
            };
            for (a, b) in acc.iter_mut().zip(&r) {
                *a += w * b / n as f64;
            }
            r = self.cyclic_shift(&r);
        }
        acc
    }

    /// Natural modes of the mean-stiffness model, sorted by frequency, classified.
    pub fn modes(&self) -> Result<Vec<Mode>, GearError> {
        self.modal_analysis().map(|a| a.modes)
    }

    /// Natural modes with the conditioning of the eigenproblem (see [`ModalAnalysis`]); an error
    /// when the lowest elastic frequency cannot be computed to [`MODAL_TOLERANCE`].
    #[allow(clippy::too_many_lines)] // to be split; listed in docs/architecture.md
    pub fn modal_analysis(&self) -> Result<ModalAnalysis, GearError> {
        let n = self.dofs();
        let np = self.layout.planets;
        let k = self.stiffness_matrix();
        let isq: Vec<f64> = self.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
        let a = DMatrix::from_fn(n, n, |i, j| k[(i, j)] * isq[i] * isq[j]);
        if a.iter().any(|x| !x.is_finite()) {
            return Err(GearError::Numerical(
                "the mass-normalised stiffness matrix has non-finite entries (stiffness or mass beyond the floating-point range)".into(),
            ));
        }
        // Deflate the known rigid-body rotation r: q = M^1/2 r / |M^1/2 r| is an exact null vector
        // of A = M^-1/2 K M^-1/2, so a Householder reflector H (H q = e_0) turns A into
        // [[0, 0], [0, C]] and the elastic modes are those of C. The rigid mode is then exact
        // (0 Hz, by construction) instead of whichever eigenvalues fall under a threshold.
        let mut q: DVector<f64> = DVector::from_iterator(
            n,
            self.rigid_mode
                .iter()
                .zip(&self.mass)
                .map(|(r, m)| r * m.sqrt()),
        );
        q /= q.norm();
        // |A q| / (n max|A_ij|) with A scaled first, so that huge entries do not overflow.
        let amax = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let residual = if amax > 0.0 {
            (&a * &q).unscale(amax).norm() / n as f64
        } else {
            0.0
        };
        if residual > 1e-9 {
            return Err(GearError::Numerical(format!(
                "the rigid-body rotation is not force-free in the stiffness matrix (|K r| / |K| = {residual:.3e})"
            )));
        }
        let mut w = q.clone();
        w[0] += if q[0] >= 0.0 { 1.0 } else { -1.0 };
        let ww = w.norm_squared();
        // H = I - 2 w w^T / (w^T w); H A H applied as two rank-one updates.
        let householder = |m: &DMatrix<f64>| -> DMatrix<f64> {
            let wt_m = w.transpose() * m; // 1 x n
            let mut hm = m - (&w * wt_m) * (2.0 / ww);
            let hm_w = &hm * &w; // n x 1
            hm -= (hm_w * w.transpose()) * (2.0 / ww);
            hm
        };
        let b = householder(&a);
        let c = DMatrix::from_fn(n - 1, n - 1, |i, j| {
            0.5 * (b[(i + 1, j + 1)] + b[(j + 1, i + 1)])
        });
        let eig = SymmetricEigen::try_new(c, 1e-15, 100_000).ok_or_else(|| {
            GearError::Numerical("symmetric eigen decomposition did not converge".into())
        })?;
        let mut order: Vec<usize> = (0..n - 1).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let lam: Vec<f64> = order.iter().map(|&i| eig.eigenvalues[i]).collect();
        let vecs: Vec<DVector<f64>> = order
            .iter()
            .map(|&i| {
                let v = eig.eigenvectors.column(i);
                let mut full = DVector::zeros(n);
                full.rows_mut(1, n - 1).copy_from(&v);
                let s = w.dot(&full) * 2.0 / ww;
                full - &w * s
            })
            .collect();
        let lmax = lam.iter().fold(0.0f64, |m, &x| m.max(x.abs()));
        let lmin = lam.first().copied().unwrap_or(0.0);
        // A backward-stable symmetric eigensolver has absolute eigenvalue errors of order
        // n eps |A|; the lowest eigenvalue's relative error is then n eps lmax / lmin.
        let (condition_number, relative_error) = conditioning(lmin, lmax, n);
        if relative_error.is_nan() || relative_error > MODAL_TOLERANCE {
            let dof = vecs
                .first()
                .and_then(|u| {
                    u.iter()
                        .enumerate()
                        .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
                        .map(|(i, _)| i)
                })
                .and_then(|i| self.layout.dof_names().get(i).cloned())
                .unwrap_or_default();
            return Err(GearError::Numerical(format!(
                "the modal eigenproblem is ill-conditioned: the largest and smallest elastic eigenvalues of M^-1/2 K M^-1/2 differ by {condition_number:.3e} \
                 (lowest elastic mode mostly `{dof}`), so its frequency would carry a relative error up to {relative_error:.1e} (limit {MODAL_TOLERANCE:e}); \
                 bring the stiffnesses (gearbox.*_n_per_m) and masses (gearbox.*_mass_kg, *_inertia_kg_m2) closer to each other"
            )));
        }
        let classes: Vec<usize> = (0..=np / 2).collect();
        let symmetric = self.config.equally_spaced();

        let mut modes = Vec::with_capacity(n);
        modes.push(Mode {
            frequency_hz: 0.0,
            class: ModeClass::RigidBody,
            harmonic: 0,
            multiplicity: 1,
            purity: 1.0,
            shape: q.iter().zip(&isq).map(|(x, s)| x * s).collect(),
        });
        let n_el = n - 1;
        let mut i = 0;
        while i < n_el {
            // Cluster of (numerically) equal eigenvalues.
            let mut j = i + 1;
            while j < n_el && (lam[j] - lam[i]).abs() <= 1e-8 * lam[i].abs() + 1e-12 * lmax {
                j += 1;
            }
            let d = j - i;
            let b: Vec<&DVector<f64>> = vecs[i..j].iter().collect();
            let lam_c = lam[i..j].iter().sum::<f64>() / d as f64;
            let rigid = false;
            let freq = |l: f64| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
            let to_shape =
                |u: &DVector<f64>| -> Vec<f64> { u.iter().zip(&isq).map(|(x, s)| x * s).collect() };
            if symmetric {
                // Split the eigenspace by harmonic class; all planet-mode harmonics 2..=N-2 share
                // one frequency in theory, so their dimensions add up to one multiplicity.
                let mut parts: Vec<(usize, f64, DVector<f64>)> = Vec::new();
                let mut dims = vec![0usize; classes.len()];
                for &kc in &classes {
                    // P = B^T Pi_k B (d x d); its eigenvectors with eigenvalue ~1 span this class.
                    let pb: Vec<Vec<f64>> = b
                        .iter()
                        .map(|u| self.project_class(u.as_slice(), kc))
                        .collect();
                    let p: DMatrix<f64> = DMatrix::from_fn(d, d, |r, c| {
                        b[r].iter().zip(&pb[c]).map(|(x, y)| x * y).sum()
                    });
                    let pe = SymmetricEigen::new(p);
                    for (col, &e) in pe.eigenvalues.iter().enumerate() {
                        if e <= 0.5 {
                            continue;
                        }
                        dims[kc] += 1;
                        let mut u = DVector::zeros(n);
                        for (r, br) in b.iter().enumerate() {
                            u += *br * pe.eigenvectors[(r, col)];
                        }
                        let nu = u.norm();
                        if nu > 0.0 {
                            u /= nu;
                        }
                        parts.push((kc, e, u));
                    }
                }
                for (kc, e, u) in parts {
                    let class = class_of(kc, np, rigid);
                    let multiplicity: usize = classes
                        .iter()
                        .filter(|&&k2| class_of(k2, np, rigid) == class)
                        .map(|&k2| dims[k2])
                        .sum();
                    modes.push(Mode {
                        frequency_hz: freq(lam_c),
                        class,
                        harmonic: kc,
                        multiplicity,
                        purity: e.min(1.0),
                        shape: to_shape(&u),
                    });
                }
            } else {
                for (r, u) in b.iter().enumerate() {
                    let mut best = (0usize, -1.0f64);
                    for &kc in &classes {
                        let pu = self.project_class(u.as_slice(), kc);
                        let e: f64 = u.iter().zip(&pu).map(|(x, y)| x * y).sum();
                        if e > best.1 {
                            best = (kc, e);
                        }
                    }
                    modes.push(Mode {
                        frequency_hz: freq(lam[i + r]),
                        class: class_of(best.0, np, rigid),
                        harmonic: best.0,
                        multiplicity: d,
                        purity: best.1.min(1.0),
                        shape: to_shape(u),
                    });
                }
            }
            i = j;
        }
        if modes.len() != n {
            return Err(GearError::Numerical(format!(
                "mode classification found {} modes for {n} DOFs",
                modes.len()
            )));
        }
        modes.sort_by(|a, b| {
            a.frequency_hz
                .total_cmp(&b.frequency_hz)
                .then(a.harmonic.cmp(&b.harmonic))
        });
        Ok(ModalAnalysis {
            modes,
            condition_number,
            relative_error,
        })
    }
}

fn class_of(k: usize, n: usize, rigid: bool) -> ModeClass {
    if rigid {
        ModeClass::RigidBody
    } else if k == 0 {
        ModeClass::Rotational
    } else if k == 1 || k + 1 == n {
        ModeClass::Translational
    } else {
        ModeClass::Planet
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The refusal threshold: n eps cond against MODAL_TOLERANCE, a non-positive lowest
    /// eigenvalue (a mechanism) always refused.
    #[test]
    fn conditioning_bound() {
        let (c, e) = conditioning(1.0, 1e6, 44);
        assert_eq!(c, 1e6);
        assert!((e - 44.0 * f64::EPSILON * 1e6).abs() < 1e-20 && e <= MODAL_TOLERANCE);
        let (_, e) = conditioning(1.0, 1e290, 44);
        assert!(e > MODAL_TOLERANCE);
        for lmin in [0.0, -1.0, f64::NAN] {
            let (c, e) = conditioning(lmin, 1.0, 44);
            assert!(c.is_infinite() && (e.is_nan() || e > MODAL_TOLERANCE));
        }
    }
}
