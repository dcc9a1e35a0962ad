//! Discrete building blocks of the controllers: a first-order low-pass filter (bilinear/Tustin
//! discretisation of `1 / (s / omega_c + 1)`, as ROSCO's `LPFilter`), a PI controller with
//! integrator clamping (anti-windup: the integral term is held inside the output limits, so a
//! saturated loop recovers without delay), a rate limiter, and linear table interpolation with
//! end values held.

/// First-order low-pass filter `y' = omega_c (u - y)`, Tustin-discretised.
#[derive(Debug, Clone, Copy)]
pub struct LowPass {
    /// Corner frequency, rad/s.
    corner_rad_s: f64,
    /// Last input.
    u_last: f64,
    /// Last output.
    y_last: f64,
}

impl LowPass {
    /// Filter with corner `corner_rad_s`, initialised in steady state at `y0`.
    pub fn new(corner_rad_s: f64, y0: f64) -> Self {
        LowPass {
            corner_rad_s,
            u_last: y0,
            y_last: y0,
        }
    }

    /// Advance by `dt_s` with input `u`; returns the filtered value.
    #[inline]
    pub fn step(&mut self, u: f64, dt_s: f64) -> f64 {
        let w = self.corner_rad_s * dt_s;
        let y = ((2.0 - w) * self.y_last + w * (u + self.u_last)) / (2.0 + w);
        self.u_last = u;
        self.y_last = y;
        y
    }

    /// The last output.
    pub fn value(&self) -> f64 {
        self.y_last
    }
}

/// PI controller `y = kp e + integral(ki e dt)`, integral and output clamped to `[lo, hi]`.
#[derive(Debug, Clone, Copy)]
pub struct Pi {
    /// Integral term.
    integral: f64,
}

impl Pi {
    /// Controller whose integral starts at `y0` (output `y0` for zero error).
    pub fn new(y0: f64) -> Self {
        Pi { integral: y0 }
    }

    /// Advance with error `e`, gains `kp`, `ki`, limits `[lo, hi]`, step `dt_s`.
    #[inline]
    pub fn step(&mut self, e: f64, kp: f64, ki: f64, lo: f64, hi: f64, dt_s: f64) -> f64 {
        self.integral = bound(self.integral + dt_s * ki * e, lo, hi);
        bound(kp * e + self.integral, lo, hi)
    }
}

/// `x` held in `[lo, hi]`: the same value as `f64::clamp` whenever `lo <= hi`, but it never
/// panics (`f64::clamp` does when `lo > hi` or a bound is NaN; then this gives `hi`, or `x` for a
/// NaN bound). The controller's bounds come from a `DISCON.IN` that is checked as a whole
/// (`RoscoParams::check`) and from the run's state; an input the checks miss must not abort
/// the process (reliability review, defect 1: `VS_MinOMSpd` above `VS_RefSpd` panicked here).
#[inline]
#[allow(clippy::manual_clamp)] // f64::clamp is exactly what must not be called
pub fn bound(x: f64, lo: f64, hi: f64) -> f64 {
    let mut y = x;
    if y < lo {
        y = lo;
    }
    if y > hi {
        y = hi;
    }
    y
}

/// Limit the change from `last` to `target` to `[min_rate, max_rate] dt`.
#[inline]
pub fn rate_limit(target: f64, last: f64, min_rate: f64, max_rate: f64, dt_s: f64) -> f64 {
    bound(target, last + min_rate * dt_s, last + max_rate * dt_s)
}

/// Linear interpolation in the table `(xs, ys)` (xs increasing), end values held.
#[inline]
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if n == 0 {
        return 0.0;
    }
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let mut i = 1;
    while xs[i] < x {
        i += 1;
    }
    let f = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    ys[i - 1] + f * (ys[i] - ys[i - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_pass_matches_the_exponential_step_response() {
        // unit step: y(t) = 1 - exp(-omega t); Tustin's error is O((omega dt)^2) ~ 1e-6 here
        let mut f = LowPass::new(1.5, 0.0);
        let dt = 0.001;
        let mut y = 0.0;
        for _ in 0..2000 {
            y = f.step(1.0, dt);
        }
        let exact = 1.0 - (-1.5f64 * 2.0).exp();
        assert!((y - exact).abs() < 1e-3, "{y} {exact}");
    }

    #[test]
    fn pi_integral_is_clamped_so_it_recovers_at_once() {
        let mut pi = Pi::new(0.0);
        for _ in 0..1000 {
            pi.step(1.0, 0.0, 1.0, -1.0, 1.0, 0.1);
        }
        // after long saturation at +1, a negative error moves the output off the limit at once
        let y = pi.step(-1.0, 0.5, 1.0, -1.0, 1.0, 0.1);
        assert!((y - (1.0 - 0.1 - 0.5)).abs() < 1e-12, "{y}");
    }

    #[test]
    fn interp_and_rate_limit() {
        assert_eq!(interp(&[0.0, 1.0], &[0.0, 10.0], 0.25), 2.5);
        assert_eq!(interp(&[0.0, 1.0], &[0.0, 10.0], 5.0), 10.0);
        assert_eq!(rate_limit(5.0, 1.0, -1.0, 2.0, 0.5), 2.0);
        assert_eq!(rate_limit(-5.0, 1.0, -1.0, 2.0, 0.5), 0.5);
    }

    /// `bound` is `f64::clamp` wherever that is defined (bit for bit, so results do not move),
    /// and total where `clamp` panics.
    #[test]
    fn bound_equals_clamp_and_never_panics() {
        let xs = [
            -1e300,
            -2.0,
            -0.0,
            0.0,
            0.5,
            1.0,
            3.0,
            f64::INFINITY,
            f64::NAN,
        ];
        for &x in &xs {
            for (lo, hi) in [(-1.0, 1.0), (0.0, 0.0), (-f64::INFINITY, 2.0)] {
                let (a, b) = (bound(x, lo, hi), x.clamp(lo, hi));
                assert!(
                    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                    "{x}"
                );
            }
            assert_eq!(bound(x, 2.0, 1.0).is_nan(), x.is_nan());
            let _ = bound(x, f64::NAN, 1.0);
            let _ = bound(x, 0.0, f64::NAN);
        }
        assert_eq!(bound(0.0, 2.0, 1.0), 1.0);
    }
}
