//! Modal analysis of the mean-stiffness model and planet-phase classification (Lin & Parker 1999;
//! Eritenel & Parker 2009 for helical sets).
//!
//! Frequencies from the symmetric eigenproblem of M^-1/2 K M^-1/2 (gyroscopic terms neglected, so
//! the result holds at zero carrier speed). Classification: with N equally spaced identical planets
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
use crate::model::{GearModel, Side};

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
        let n = self.dofs();
        let np = self.layout.planets;
        let k = self.stiffness_matrix();
        let isq: Vec<f64> = self.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
        let a = DMatrix::from_fn(n, n, |i, j| k[(i, j)] * isq[i] * isq[j]);
        let eig = SymmetricEigen::try_new(a, 1e-15, 100_000).ok_or_else(|| {
            GearError::Numerical("symmetric eigen decomposition did not converge".into())
        })?;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let lam: Vec<f64> = order.iter().map(|&i| eig.eigenvalues[i]).collect();
        let vecs: Vec<DVector<f64>> = order
            .iter()
            .map(|&i| eig.eigenvectors.column(i).into_owned())
            .collect();
        let lmax = lam.iter().fold(0.0f64, |m, &x| m.max(x.abs()));
        let classes: Vec<usize> = (0..=np / 2).collect();
        let symmetric = self.config.equally_spaced();

        let mut modes = Vec::with_capacity(n);
        let mut i = 0;
        while i < n {
            // Cluster of (numerically) equal eigenvalues.
            let mut j = i + 1;
            while j < n && (lam[j] - lam[i]).abs() <= 1e-8 * lam[i].abs() + 1e-12 * lmax {
                j += 1;
            }
            let d = j - i;
            let b: Vec<&DVector<f64>> = vecs[i..j].iter().collect();
            let lam_c = lam[i..j].iter().sum::<f64>() / d as f64;
            let rigid = lam_c.abs() <= 1e-9 * lmax;
            let freq = |l: f64| {
                if rigid {
                    0.0
                } else {
                    l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
                }
            };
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
        Ok(modes)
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
