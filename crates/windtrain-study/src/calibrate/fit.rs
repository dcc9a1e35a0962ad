//! The solver: bounded Levenberg-Marquardt on parameters scaled to the unit box, apart from the
//! problem it solves (any [`LeastSquares`]: residuals r(u) for u in [0, 1]^n).
//!
//! The damped normal equations (J^T J + lambda diag(J^T J)) du = -J^T r are solved with nalgebra's
//! LU decomposition (a handful of parameters, and the damping keeps the system regular); the
//! singular values that decide uniqueness come from the SVD of J itself, not from J^T J, whose
//! condition number is the square of J's.

use nalgebra::{DMatrix, DVector};

use crate::error::StudyError;

/// A least-squares problem on the unit box: residuals of scaled parameters u in [0, 1]^n.
pub(super) trait LeastSquares {
    /// The residuals (achieved minus target) at `u`.
    fn residual(&mut self, u: &[f64]) -> Result<Vec<f64>, StudyError>;
    /// The forward-difference step for parameter `c` (in u).
    fn difference_step(&self, c: usize) -> f64;
}

/// Forward-difference Jacobian d r / d u at `u` with residuals `r` (backward at the upper bound).
pub(super) fn jacobian<P: LeastSquares>(
    p: &mut P,
    u: &[f64],
    r: &[f64],
) -> Result<DMatrix<f64>, StudyError> {
    let mut j = DMatrix::zeros(r.len(), u.len());
    for c in 0..u.len() {
        let d = p.difference_step(c);
        let d = if u[c] + d > 1.0 { -d } else { d };
        let mut v = u.to_vec();
        v[c] += d;
        let rv = p.residual(&v)?;
        for (k, (a, b)) in rv.iter().zip(r).enumerate() {
            j[(k, c)] = (a - b) / d;
        }
    }
    Ok(j)
}

/// Singular values of `j`, largest first (from its SVD).
pub(super) fn singular_values(j: &DMatrix<f64>) -> Vec<f64> {
    if j.is_empty() {
        return Vec::new();
    }
    let mut sv: Vec<f64> = j.singular_values().iter().copied().collect();
    sv.sort_by(|x, y| y.total_cmp(x));
    sv.resize(j.ncols(), 0.0);
    sv
}

/// One finished iteration from one starting point.
#[derive(Debug, Clone)]
pub(super) struct Fit {
    /// The solution, scaled.
    pub u: Vec<f64>,
    /// Where the iteration started, scaled.
    pub u_start: Vec<f64>,
    /// Residuals at the solution.
    pub r: Vec<f64>,
    /// Sum of squared residuals at the solution.
    pub cost: f64,
    /// Iterations taken.
    pub iterations: usize,
}

fn cost_of(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

/// Solve the damped normal equations on the free parameters; `None` when singular.
fn damped_step(
    a: &DMatrix<f64>,
    g: &DVector<f64>,
    free: &[usize],
    lambda: f64,
) -> Option<Vec<f64>> {
    let n = free.len();
    let aa = DMatrix::from_fn(n, n, |x, y| {
        let v = a[(free[x], free[y])];
        if x == y {
            v + lambda * a[(free[x], free[x])].max(1e-12)
        } else {
            v
        }
    });
    let bb = DVector::from_fn(n, |x, _| -g[free[x]]);
    aa.lu().solve(&bb).map(|s| s.iter().copied().collect())
}

/// Bounded Levenberg-Marquardt from `u0`: at most `max_it` iterations, stopping when every
/// residual is below 1e-3 `tol` or no step lowers the cost. A parameter on a bound whose descent
/// direction points outside the box is held for that iteration.
pub(super) fn levenberg_marquardt<P: LeastSquares>(
    p: &mut P,
    u0: Vec<f64>,
    max_it: usize,
    tol: f64,
) -> Result<Fit, StudyError> {
    let n = u0.len();
    let mut u = u0.clone();
    let mut r = p.residual(&u)?;
    let mut cost = cost_of(&r);
    let mut lambda = 1e-3;
    let mut it = 0;
    while it < max_it {
        if r.iter().all(|x| x.abs() <= 1e-3 * tol) {
            break;
        }
        it += 1;
        let j = jacobian(p, &u, &r)?;
        let a = j.transpose() * &j;
        let g = j.transpose() * DVector::from_column_slice(&r);
        let free: Vec<usize> = (0..n)
            .filter(|&k| !((u[k] <= 0.0 && g[k] > 0.0) || (u[k] >= 1.0 && g[k] < 0.0)))
            .collect();
        if free.is_empty() {
            break;
        }
        let mut accepted = false;
        while lambda < 1e12 {
            let Some(step) = damped_step(&a, &g, &free, lambda) else {
                lambda *= 4.0;
                continue;
            };
            let mut un = u.clone();
            for (x, &k) in free.iter().enumerate() {
                un[k] = (u[k] + step[x]).clamp(0.0, 1.0);
            }
            let moved = un
                .iter()
                .zip(&u)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            if moved < 1e-12 {
                lambda *= 4.0;
                continue;
            }
            let rn = p.residual(&un)?;
            let cn = cost_of(&rn);
            if cn < cost {
                u = un;
                r = rn;
                let improvement = cost - cn;
                cost = cn;
                lambda = (lambda / 3.0).max(1e-9);
                accepted = true;
                if improvement < 1e-14 * cost.max(1e-30) {
                    it = max_it;
                }
                break;
            }
            lambda *= 4.0;
        }
        if !accepted {
            break;
        }
    }
    Ok(Fit {
        u,
        u_start: u0,
        r,
        cost,
        iterations: it,
    })
}

/// Deterministic, well-spread points in [0, 1]^n (Halton sequence, bases 2, 3, 5, ...).
pub(super) fn halton(i: usize, n: usize) -> Vec<f64> {
    const PRIMES: [usize; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    (0..n)
        .map(|d| {
            let b = PRIMES[d % PRIMES.len()];
            let (mut f, mut r, mut k) = (1.0, 0.0, i + 1);
            while k > 0 {
                f /= b as f64;
                r += f * (k % b) as f64;
                k /= b;
            }
            r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// r(u) = A u - b on the unit box, with a known solution inside it.
    struct Linear {
        a: DMatrix<f64>,
        b: DVector<f64>,
    }

    impl LeastSquares for Linear {
        fn residual(&mut self, u: &[f64]) -> Result<Vec<f64>, StudyError> {
            let r = &self.a * DVector::from_column_slice(u) - &self.b;
            Ok(r.iter().copied().collect())
        }
        fn difference_step(&self, _: usize) -> f64 {
            1e-6
        }
    }

    #[test]
    fn a_linear_problem_is_solved_and_a_bound_is_held() {
        let a = DMatrix::from_row_slice(3, 2, &[2.0, 1.0, 1.0, 3.0, 0.5, -1.0]);
        let truth = DVector::from_column_slice(&[0.3, 0.6]);
        let mut p = Linear {
            b: &a * &truth,
            a: a.clone(),
        };
        let f = levenberg_marquardt(&mut p, vec![0.9, 0.1], 50, 1e-10).unwrap();
        // A consistent linear system: Gauss-Newton converges in one or two steps, so the
        // solution equals the truth to round-off of the finite-difference Jacobian (exact for a
        // linear residual up to 1e-10 relative).
        assert!(
            (f.u[0] - 0.3).abs() < 1e-8 && (f.u[1] - 0.6).abs() < 1e-8,
            "{:?}",
            f.u
        );
        // A truth outside the box: the fit stops on the bound (u_0 = 1), not beyond it.
        let truth = DVector::from_column_slice(&[1.4, 0.2]);
        p.b = &a * &truth;
        let f = levenberg_marquardt(&mut p, vec![0.5, 0.5], 50, 1e-10).unwrap();
        assert!(f.u.iter().all(|u| (0.0..=1.0).contains(u)), "{:?}", f.u);
        assert_eq!(f.u[0], 1.0);
    }

    #[test]
    fn singular_values_come_from_the_svd_of_j() {
        // J = U diag(1e4, 1e-4) V^T with orthogonal U, V: the SVD returns both values to
        // round-off, where the eigenvalues of J^T J (1e8 and 1e-8) lose the small one in the
        // sum with the large one at double precision (1e-8 is below 1e8 * 2.2e-16 * n).
        let (c, s) = (0.6_f64, 0.8_f64);
        let u = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]);
        let v = DMatrix::from_row_slice(2, 2, &[s, c, -c, s]);
        let d = DMatrix::from_diagonal(&DVector::from_column_slice(&[1e4, 1e-4]));
        let j = &u * d * v.transpose();
        let sv = singular_values(&j);
        assert!((sv[0] / 1e4 - 1.0).abs() < 1e-12, "{sv:?}");
        assert!((sv[1] / 1e-4 - 1.0).abs() < 1e-6, "{sv:?}");
    }

    #[test]
    fn halton_points_are_inside_the_box_and_distinct() {
        let pts: Vec<Vec<f64>> = (0..8).map(|i| halton(i, 3)).collect();
        assert!(pts.iter().flatten().all(|x| *x > 0.0 && *x < 1.0));
        assert_eq!(pts[0], vec![0.5, 1.0 / 3.0, 0.2]);
        for i in 0..pts.len() {
            for k in i + 1..pts.len() {
                assert_ne!(pts[i], pts[k]);
            }
        }
    }
}
