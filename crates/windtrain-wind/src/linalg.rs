//! Small dense linear algebra for the synthesis: Cholesky factor of a coherence matrix, lower
//! triangular solves, and real-lower-triangular times complex products (plain row-major `Vec<f64>`).
//!
//! The Cholesky factor is the exact D L factorisation's L (Gamma = L L^T, section 2.3's "Cholesky
//! decomposition"); entries below the coherence floor are zeroed by the caller so high
//! frequencies never run through subnormal arithmetic.

use num_complex::Complex64;
use windtrain_core::{Cancelled, Progress};

/// Lower Cholesky factor of the symmetric n x n row-major matrix `a` (only the lower triangle is
/// read). Returns `None` if a pivot is not positive (the matrix is not positive definite).
pub fn cholesky(a: &[f64], n: usize) -> Option<Vec<f64>> {
    // A fresh Progress is never cancelled.
    cholesky_checked(a, n, &Progress::new()).ok().flatten()
}

/// [`cholesky`], checking `progress` for cancellation before every column (a column of the
/// largest factor the memory bound allows, n ~ 10^4, is ~n^2/4 multiply-adds, a few ms).
pub fn cholesky_checked(
    a: &[f64],
    n: usize,
    progress: &Progress,
) -> Result<Option<Vec<f64>>, Cancelled> {
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        progress.check()?;
        let [s] = row_dots::<1>(&l, n, j, j, [a[j * n + j]]);
        if s.is_nan() || s <= 0.0 || !s.is_finite() {
            return Ok(None);
        }
        let d = s.sqrt();
        l[j * n + j] = d;
        // The rows below in blocks: independent accumulators keep the FPU busy (one dot product
        // alone waits on each subtraction); every sum still runs over k in order, so the factor is
        // bit-identical to the one-row-at-a-time loop.
        let mut i = j + 1;
        while i < n {
            let r = (n - i).min(DOT_BLOCK);
            if r == DOT_BLOCK {
                let s =
                    row_dots::<DOT_BLOCK>(&l, n, i, j, std::array::from_fn(|t| a[(i + t) * n + j]));
                for (t, s) in s.into_iter().enumerate() {
                    l[(i + t) * n + j] = flush_tiny(s / d);
                }
            } else {
                for t in i..i + r {
                    let [s] = row_dots::<1>(&l, n, t, j, [a[t * n + j]]);
                    l[t * n + j] = flush_tiny(s / d);
                }
            }
            i += r;
        }
    }
    Ok(Some(l))
}

/// Rows factored together in [`cholesky_checked`] (eight independent sums).
const DOT_BLOCK: usize = 8;

/// `init[t] - sum_k l[i + t][k] l[j][k]` over k < j, each sum in increasing k (row-major `l`).
fn row_dots<const R: usize>(l: &[f64], n: usize, i: usize, j: usize, init: [f64; R]) -> [f64; R] {
    let rj = &l[j * n..j * n + j];
    let rows: [&[f64]; R] = std::array::from_fn(|t| &l[(i + t) * n..(i + t) * n + j]);
    let mut s = init;
    for (k, &y) in rj.iter().enumerate() {
        for t in 0..R {
            s[t] -= rows[t][k] * y;
        }
    }
    s
}

/// Flush tiny values: they carry no information and would be subnormal.
fn flush_tiny(v: f64) -> f64 {
    if v.abs() < 1e-150 { 0.0 } else { v }
}

/// Cholesky with diagonal jitter as a repair: tries `a`, then `a + eps I` for eps = 1e-12 .. 1e-6.
/// Returns the factor and the jitter used (0 if none).
pub fn cholesky_repaired(a: &[f64], n: usize) -> Option<(Vec<f64>, f64)> {
    // A fresh Progress is never cancelled.
    cholesky_repaired_checked(a, n, &Progress::new())
        .ok()
        .flatten()
}

/// [`cholesky_repaired`], checking `progress` for cancellation in every factorisation.
pub fn cholesky_repaired_checked(
    a: &[f64],
    n: usize,
    progress: &Progress,
) -> Result<Option<(Vec<f64>, f64)>, Cancelled> {
    if let Some(l) = cholesky_checked(a, n, progress)? {
        return Ok(Some((l, 0.0)));
    }
    let mut b = a.to_vec();
    for e in [1e-12, 1e-10, 1e-8, 1e-6] {
        for i in 0..n {
            b[i * n + i] = a[i * n + i] + e;
        }
        if let Some(l) = cholesky_checked(&b, n, progress)? {
            return Ok(Some((l, e)));
        }
    }
    Ok(None)
}

/// out = L x for lower-triangular row-major `l` (n x n) and complex `x`.
pub fn lower_mul(l: &[f64], n: usize, x: &[Complex64], out: &mut [Complex64]) {
    // A fresh Progress is never cancelled.
    let _ = lower_mul_checked(l, n, x, out, &Progress::new());
}

/// [`lower_mul`], checking `progress` for cancellation every 64 rows.
pub fn lower_mul_checked(
    l: &[f64],
    n: usize,
    x: &[Complex64],
    out: &mut [Complex64],
    progress: &Progress,
) -> Result<(), Cancelled> {
    for i in 0..n {
        if i % 64 == 0 {
            progress.check()?;
        }
        let row = &l[i * n..i * n + i + 1];
        let mut s = Complex64::new(0.0, 0.0);
        for (a, b) in row.iter().zip(&x[..=i]) {
            s += b * *a;
        }
        out[i] = s;
    }
    Ok(())
}

/// Solve M c = r in place (`r` becomes c) for lower-triangular row-major `m` (n x n).
pub fn lower_solve(m: &[f64], n: usize, r: &mut [f64]) {
    // A fresh Progress is never cancelled.
    let _ = lower_solve_checked(m, n, r, &Progress::new());
}

/// [`lower_solve`], checking `progress` for cancellation every 64 rows.
pub fn lower_solve_checked(
    m: &[f64],
    n: usize,
    r: &mut [f64],
    progress: &Progress,
) -> Result<(), Cancelled> {
    for i in 0..n {
        if i % 64 == 0 {
            progress.check()?;
        }
        let mut s = r[i];
        for k in 0..i {
            s -= m[i * n + k] * r[k];
        }
        let d = m[i * n + i];
        r[i] = if d != 0.0 { s / d } else { 0.0 };
    }
    Ok(())
}

/// Y = A X B^T for lower-triangular `a` (p x p), `b` (q x q) and complex `x` (p x q, row-major).
pub fn kron_apply(a: &[f64], p: usize, b: &[f64], q: usize, x: &[Complex64], y: &mut [Complex64]) {
    // T = X B^T: T[i][j] = sum_{k <= j} X[i][k] B[j][k]
    let mut t = vec![Complex64::new(0.0, 0.0); p * q];
    for i in 0..p {
        let xi = &x[i * q..(i + 1) * q];
        for j in 0..q {
            let bj = &b[j * q..j * q + j + 1];
            let mut s = Complex64::new(0.0, 0.0);
            for (xv, bv) in xi.iter().zip(bj) {
                s += xv * *bv;
            }
            t[i * q + j] = s;
        }
    }
    // Y = A T: Y[i] = sum_{k <= i} A[i][k] T[k]
    for i in 0..p {
        let yi = &mut y[i * q..(i + 1) * q];
        yi.iter_mut().for_each(|v| *v = Complex64::new(0.0, 0.0));
        for k in 0..=i {
            let aik = a[i * p + k];
            if aik == 0.0 {
                continue;
            }
            for (yv, tv) in yi.iter_mut().zip(&t[k * q..(k + 1) * q]) {
                *yv += tv * aik;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_reproduces_matrix_and_kronecker_identity() {
        // KMS matrix rho^|i-j|: its factor has the closed form L_i0 = rho^i,
        // L_ij = rho^(i-j) sqrt(1 - rho^2) (reference/wind.md section 3).
        let n: usize = 6;
        let rho: f64 = 0.7;
        let a: Vec<f64> = (0..n * n)
            .map(|k| rho.powi((k / n).abs_diff(k % n) as i32))
            .collect();
        let l = cholesky(&a, n).unwrap();
        for i in 0..n {
            for j in 0..=i {
                let e = if j == 0 {
                    rho.powi(i as i32)
                } else {
                    rho.powi((i - j) as i32) * (1.0 - rho * rho).sqrt()
                };
                assert!((l[i * n + j] - e).abs() < 1e-14);
            }
        }
        // (A (x) B) vec(X) == vec(A X B^T) for row-major vec.
        let (p, q) = (3, 2);
        let la = cholesky(&[2.0, 0.5, 0.1, 0.5, 1.0, 0.2, 0.1, 0.2, 1.5], p).unwrap();
        let lb = cholesky(&[1.0, 0.3, 0.3, 1.0], q).unwrap();
        let x: Vec<Complex64> = (0..p * q)
            .map(|k| Complex64::new(k as f64, 1.0 - k as f64))
            .collect();
        let mut y = vec![Complex64::new(0.0, 0.0); p * q];
        kron_apply(&la, p, &lb, q, &x, &mut y);
        let mut kron = vec![0.0; p * q * p * q];
        for i in 0..p {
            for j in 0..q {
                for k in 0..p {
                    for m in 0..q {
                        kron[(i * q + j) * p * q + k * q + m] = la[i * p + k] * lb[j * q + m];
                    }
                }
            }
        }
        let mut y2 = vec![Complex64::new(0.0, 0.0); p * q];
        lower_mul(&kron, p * q, &x, &mut y2);
        for (a, b) in y.iter().zip(&y2) {
            assert!((a - b).norm() < 1e-12);
        }
    }
}
