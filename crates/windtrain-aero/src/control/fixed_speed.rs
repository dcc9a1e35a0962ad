//! Fixed-speed, pitch-regulated power control for the paper's turbine above rated: the rotor speed
//! stays prescribed (11 rpm), a PI controller on the low-pass filtered electrical power pitches
//! the blades towards feather to hold the rated power, with angle and rate limits and integrator
//! clamping (anti-windup). Below rated the pitch rests at its minimum.
//!
//! Gain schedule from the stage's own steady solver (as ROSCO's tuning does from Cp tables): for
//! pitch angles `beta_j` on a grid, the wind speed `V_j` at which the steady rotor gives the rated
//! power is found by the Illinois method, and the sensitivity `G_j = dP/dbeta` there by a central difference
//! (negative on the feathering branch). The gains `Kp = kappa / |G|`, `Ki = 1 / (T_i |G|)` make the
//! loop (quasi-static aerodynamics, power filter of corner `omega_f`) a second-order system with
//! the same poles at every operating point.

use serde::{Deserialize, Serialize};
use windtrain_core::validate::in_range;
use windtrain_core::{ConfigError, Validate};

use crate::control::blocks::{LowPass, Pi, interp, rate_limit};
use crate::rotor::{OperatingPoint, blank_solution, steady_point_with};
use crate::{AeroError, Turbine};

/// Settings of the fixed-speed pitch-regulated mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FixedSpeedConfig {
    /// Power to hold, W (0: the drivetrain's rated electrical power).
    pub rated_power_w: f64,
    /// Minimum (fine) pitch, deg.
    pub min_pitch_deg: f64,
    /// Maximum pitch, deg.
    pub max_pitch_deg: f64,
    /// Pitch rate limit (both directions), deg/s.
    pub max_pitch_rate_deg_s: f64,
    /// Corner frequency of the low-pass filter on the measured power, rad/s.
    pub power_filter_rad_s: f64,
    /// Integral time `T_i` of the PI loop, s.
    pub integral_time_s: f64,
    /// Proportional fraction `kappa` (Kp |dP/dbeta|), -.
    pub proportional_fraction: f64,
    /// Spacing of the gain-schedule pitch grid, deg.
    pub schedule_step_deg: f64,
}

impl Default for FixedSpeedConfig {
    fn default() -> Self {
        FixedSpeedConfig {
            rated_power_w: 0.0,
            min_pitch_deg: 0.0,
            max_pitch_deg: 45.0,
            max_pitch_rate_deg_s: 8.0,
            power_filter_rad_s: 2.0,
            integral_time_s: 1.0,
            proportional_fraction: 0.3,
            schedule_step_deg: 2.5,
        }
    }
}

impl Validate for FixedSpeedConfig {
    fn validate(&self) -> Result<(), ConfigError> {
        let f = "control.fixed_speed.";
        in_range(
            &format!("{f}rated_power_w"),
            self.rated_power_w,
            0.0,
            1e9,
            "W",
        )?;
        in_range(
            &format!("{f}min_pitch_deg"),
            self.min_pitch_deg,
            -30.0,
            60.0,
            "deg",
        )?;
        in_range(
            &format!("{f}max_pitch_deg"),
            self.max_pitch_deg,
            self.min_pitch_deg + 1.0,
            90.0,
            "deg",
        )?;
        in_range(
            &format!("{f}max_pitch_rate_deg_s"),
            self.max_pitch_rate_deg_s,
            0.1,
            50.0,
            "deg/s",
        )?;
        in_range(
            &format!("{f}power_filter_rad_s"),
            self.power_filter_rad_s,
            0.01,
            100.0,
            "rad/s",
        )?;
        in_range(
            &format!("{f}integral_time_s"),
            self.integral_time_s,
            0.05,
            100.0,
            "s",
        )?;
        in_range(
            &format!("{f}proportional_fraction"),
            self.proportional_fraction,
            0.0,
            5.0,
            "-",
        )?;
        in_range(
            &format!("{f}schedule_step_deg"),
            self.schedule_step_deg,
            0.1,
            10.0,
            "deg",
        )?;
        Ok(())
    }
}

/// The tuned controller and its state.
#[derive(Debug, Clone)]
pub struct FixedSpeedController {
    /// Held power, W.
    pub rated_power_w: f64,
    /// Schedule pitch angles, rad.
    pub schedule_pitch_rad: Vec<f64>,
    /// Sensitivity dP/dbeta of the electrical power at rated power, W/rad.
    pub schedule_dp_dpitch_w_per_rad: Vec<f64>,
    kp: Vec<f64>,
    ki: Vec<f64>,
    min_pitch_rad: f64,
    max_pitch_rad: f64,
    rate_rad_s: f64,
    filter: LowPass,
    pi: Pi,
    pitch_cmd_rad: f64,
}

impl FixedSpeedController {
    /// Tune for `turbine` at `rotor_speed_rpm` with electrical efficiency `efficiency`; start at
    /// pitch `pitch_rad` with measured power `power_w`.
    pub fn new(
        cfg: &FixedSpeedConfig,
        turbine: &Turbine,
        rotor_speed_rpm: f64,
        rated_power_w: f64,
        efficiency: f64,
        pitch_rad: f64,
        power_w: f64,
    ) -> Result<Self, AeroError> {
        let p_rated = if cfg.rated_power_w > 0.0 {
            cfg.rated_power_w
        } else {
            rated_power_w
        };
        // steady points warm-started from the previous one (the search moves in small steps)
        let weights = turbine
            .blade
            .trapezoid_weights(turbine.hub_radius_m, turbine.tip_radius_m);
        let ne = turbine.blade.len();
        let mut phi = vec![f64::NAN; ne];
        let mut el = vec![blank_solution(); ne];
        let mut scratch = vec![blank_solution(); ne];
        let mut power = |v: f64, b: f64| -> Result<f64, AeroError> {
            let op = OperatingPoint {
                wind_speed_m_s: v,
                rotor_speed_rpm,
                pitch_rad: b,
            };
            let s = steady_point_with(turbine, &op, &weights, &mut phi, &mut el, &mut scratch)?;
            Ok(s.power_w * efficiency)
        };
        let (lo, hi) = (cfg.min_pitch_deg, cfg.max_pitch_deg);
        let n = ((hi - lo) / cfg.schedule_step_deg).ceil() as usize + 1;
        let mut pitch = Vec::with_capacity(n);
        let mut sens = Vec::with_capacity(n);
        let db = 0.25f64.to_radians();
        // rated wind speed of each schedule point found so far, m/s
        let mut rated_v: Vec<f64> = Vec::with_capacity(n);
        for j in 0..n {
            let b = (lo + j as f64 * cfg.schedule_step_deg).min(hi).to_radians();
            // Illinois (modified regula falsi) in wind speed for P(V, b) = rated, to 1e-3 m/s (far
            // closer than a gain needs). The rated wind grows smoothly with pitch, so the bracket
            // is first sought around the extrapolation of the previous points (half-widths 0.25,
            // 1 and 4 m/s: two steady points each, against ~10 Illinois steps on the whole
            // range); failing that, on [2, 40] m/s, where pitch angles that need more than 40 m/s
            // are beyond cut-out and end the schedule (the last gains are held).
            let guess = match rated_v.as_slice() {
                [] => None,
                [v1] => Some(v1 + 0.5),
                [.., v0, v1] => Some(2.0 * v1 - v0),
            };
            let mut bracket = None;
            if let Some(g) = guess {
                for half in [0.25, 1.0, 4.0] {
                    let (a, c) = ((g - half).max(2.0), (g + half).min(40.0));
                    let (fa, fc) = (power(a, b)? - p_rated, power(c, b)? - p_rated);
                    if fa <= 0.0 && fc >= 0.0 {
                        bracket = Some((a, c, fa, fc));
                        break;
                    }
                }
            }
            let (mut a, mut c, mut fa, mut fc) = match bracket {
                Some(x) => x,
                None => {
                    let (a, c) = (2.0, 40.0);
                    let (fa, fc) = (power(a, b)? - p_rated, power(c, b)? - p_rated);
                    if fc < 0.0 {
                        break;
                    }
                    if fa > 0.0 {
                        continue; // rated power already at 2 m/s: not an operating point
                    }
                    (a, c, fa, fc)
                }
            };
            let mut side = 0;
            let mut v = c;
            for _ in 0..60 {
                v = (a * fc - c * fa) / (fc - fa);
                let fv = power(v, b)? - p_rated;
                if fv > 0.0 {
                    c = v;
                    fc = fv;
                    if side == 1 {
                        fa *= 0.5;
                    }
                    side = 1;
                } else {
                    a = v;
                    fa = fv;
                    if side == -1 {
                        fc *= 0.5;
                    }
                    side = -1;
                }
                if c - a < 1e-3 || fv == 0.0 {
                    break;
                }
            }
            let g = (power(v, b + db)? - power(v, b - db)?) / (2.0 * db);
            rated_v.push(v);
            pitch.push(b);
            sens.push(g);
        }
        if pitch.is_empty() {
            return Err(AeroError::OperatingPoint(format!(
                "fixed-speed control: no pitch in [{lo}, {hi}] deg reaches {p_rated} W below 40 m/s"
            )));
        }
        // a positive or tiny slope (stall side) gets the gain of the smallest usable |slope|
        let floor = sens
            .iter()
            .map(|g| g.abs())
            .fold(f64::MAX, f64::min)
            .max(1e3);
        let gabs: Vec<f64> = sens.iter().map(|g| (-g).max(floor)).collect();
        let kp = gabs.iter().map(|g| cfg.proportional_fraction / g).collect();
        let ki = gabs
            .iter()
            .map(|g| 1.0 / (cfg.integral_time_s * g))
            .collect();
        let min_pitch_rad = lo.to_radians();
        let max_pitch_rad = hi.to_radians();
        let pitch0 = pitch_rad.clamp(min_pitch_rad, max_pitch_rad);
        Ok(FixedSpeedController {
            rated_power_w: p_rated,
            schedule_pitch_rad: pitch,
            schedule_dp_dpitch_w_per_rad: sens,
            kp,
            ki,
            min_pitch_rad,
            max_pitch_rad,
            rate_rad_s: cfg.max_pitch_rate_deg_s.to_radians(),
            filter: LowPass::new(cfg.power_filter_rad_s, power_w),
            pi: Pi::new(pitch0),
            pitch_cmd_rad: pitch0,
        })
    }

    /// One call after `dt_s` with the measured electrical power `power_w`; returns the pitch
    /// command, rad.
    pub fn step(&mut self, power_w: f64, dt_s: f64) -> f64 {
        let pf = self.filter.step(power_w, dt_s);
        let kp = interp(&self.schedule_pitch_rad, &self.kp, self.pitch_cmd_rad);
        let ki = interp(&self.schedule_pitch_rad, &self.ki, self.pitch_cmd_rad);
        // too much power -> pitch towards feather (positive)
        let e = pf - self.rated_power_w;
        let b = self
            .pi
            .step(e, kp, ki, self.min_pitch_rad, self.max_pitch_rad, dt_s);
        let b = rate_limit(
            b,
            self.pitch_cmd_rad,
            -self.rate_rad_s,
            self.rate_rad_s,
            dt_s,
        );
        self.pitch_cmd_rad = b;
        b
    }
}
