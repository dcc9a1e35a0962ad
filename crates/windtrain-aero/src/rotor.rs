//! Rotor kinematics and integrated loads: where each blade element is, what inflow it sees, and
//! the rotor torque, thrust, in-plane forces and moments (paper eq. 37-38 summed over blades).
//!
//! Frames (SI, right-handed). Global: x downwind, y lateral (positive to the left looking
//! downwind, as the `Inflow` trait), z up. The rotor axis `n` points downwind and is tilted by
//! `tilt` (nose up): `n = (cos tilt, 0, -sin tilt)`; the rotor plane is spanned by `e_y = (0,1,0)`
//! and `e_up = (sin tilt, 0, cos tilt)`. Azimuth `psi` = 0 puts blade 1 straight up; blades are
//! `2 pi / B` apart; the rotor turns clockwise seen from upwind, so the blade radial direction is
//! `e_r = -sin(psi) e_y + cos(psi) e_up` (height `H + r cos(psi)` as NOTES.md; `y = -r sin(psi)`)
//! and its direction of motion `e_t = -cos(psi) e_y - sin(psi) e_up`. Cone tilts the blade upwind:
//! blade axis `b = cos(cone) e_r - sin(cone) n`; the element's normal direction is
//! `m = cos(cone) n + sin(cone) e_r`. Element inflow: `Vx = V . m`,
//! `Vy = Omega r cos(cone) - V . e_t`. Element force per span `f = Fn m + Ft e_t`; rotor torque is
//! the moment about `n`, thrust the force along `n`.
//!
//! Yaw misalignment `gamma` (run option `yaw_misalignment_rad`, time march only) turns the whole
//! rotor about the vertical `z`: `n`, `e_y`, `e_up` (and so `b`, `m`, `e_t`) are rotated by
//! `R_z(gamma)`; positive `gamma` turns the rotor axis from `+x` towards `+y` (counter-clockwise
//! seen from above, OpenFAST's `NacYaw` sense). At `gamma = 0` the frames are the unrotated ones
//! exactly.
//!
//! Blade root moments (per blade, about the root at span `r_root` = hub radius, in the coned
//! unpitched frame: OpenFAST's `c` system): flap (out-of-plane, OpenFAST `RootMyc`)
//! `sum w_i Fn_i (s_i - r_root)`, positive bending downwind; edge (in-plane, `RootMxc`)
//! `sum w_i Ft_i (s_i - r_root)`, positive in the driving sense; aerodynamic loads only (no blade
//! mass or gravity: the turbine data have no blade mass). The blade's torque about the shaft is
//! `cos(cone) (M_edge + r_root sum w_i Ft_i)`.
//!
//! Integration over the span: trapezoid rule with zero load added at the hub and the tip radius
//! (so the tip load is exactly zero), as CCBlade does.

use crate::bem::{ElementInput, ElementSolution, StatusCounts, solve_element};
use crate::turbine::check_pitch;
use crate::{AeroError, Turbine};
use windtrain_core::ConfigError;
use windtrain_core::validate::in_range;

/// Unit vectors of the rotor at one azimuth.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BladeFrame {
    /// Blade axis (apex to tip).
    pub b: [f64; 3],
    /// Element normal (thrust direction).
    pub m: [f64; 3],
    /// Direction of blade motion.
    pub e_t: [f64; 3],
}

#[inline]
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Rotor axis `n`, lateral `e_y`, in-plane up `e_up` for a tilt angle.
#[inline]
pub(crate) fn rotor_axes(tilt_rad: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let (st, ct) = tilt_rad.sin_cos();
    ([ct, 0.0, -st], [0.0, 1.0, 0.0], [st, 0.0, ct])
}

/// [`rotor_axes`] turned about the vertical by the yaw misalignment `yaw_rad` (positive from `+x`
/// towards `+y`); exactly [`rotor_axes`] at `yaw_rad = 0`.
#[inline]
pub(crate) fn rotor_axes_yawed(tilt_rad: f64, yaw_rad: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let (n, ey, eup) = rotor_axes(tilt_rad);
    if yaw_rad == 0.0 {
        return (n, ey, eup);
    }
    let (sg, cg) = yaw_rad.sin_cos();
    let rz = |v: [f64; 3]| [cg * v[0] - sg * v[1], sg * v[0] + cg * v[1], v[2]];
    (rz(n), rz(ey), rz(eup))
}

#[inline]
pub(crate) fn blade_frame(tilt_rad: f64, cone_rad: f64, yaw_rad: f64, psi_rad: f64) -> BladeFrame {
    let (n, ey, eup) = rotor_axes_yawed(tilt_rad, yaw_rad);
    let (sp, cp) = psi_rad.sin_cos();
    let (sc, cc) = cone_rad.sin_cos();
    let mut e_r = [0.0; 3];
    let mut e_t = [0.0; 3];
    let mut b = [0.0; 3];
    let mut m = [0.0; 3];
    for k in 0..3 {
        e_r[k] = -sp * ey[k] + cp * eup[k];
        e_t[k] = -cp * ey[k] - sp * eup[k];
    }
    for k in 0..3 {
        b[k] = cc * e_r[k] - sc * n[k];
        m[k] = cc * n[k] + sc * e_r[k];
    }
    BladeFrame { b, m, e_t }
}

/// Force and moment of one blade on the hub, in global coordinates.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BladeLoads {
    pub force_n: [f64; 3],
    pub moment_n_m: [f64; 3],
    pub counts: StatusCounts,
    /// Out-of-plane (flap) root bending moment `sum w Fn (s - r_root)`, N m (positive downwind).
    pub flap_moment_n_m: f64,
    /// In-plane (edge) root bending moment `sum w Ft (s - r_root)`, N m (positive driving).
    pub edge_moment_n_m: f64,
    /// Summed tangential force `sum w Ft`, N.
    pub tangential_force_n: f64,
}

/// Solve every element of one blade at azimuth `psi` of a rotor yawed by `yaw_rad` and integrate.
/// `wind(i, y, z)` returns the global wind velocity at element `i` (sampled at the element's
/// lateral and vertical position; its downwind offset `x` is not used, see docs/model.md); `phi_prev` holds the warm-start angles and is updated;
/// `out` receives the element solutions.
#[allow(clippy::too_many_arguments)]
pub(crate) fn blade_loads(
    turbine: &Turbine,
    weights_m: &[f64],
    yaw_rad: f64,
    psi_rad: f64,
    omega_rad_s: f64,
    pitch_rad: f64,
    mut wind: impl FnMut(usize, f64, f64) -> Result<[f64; 3], AeroError>,
    phi_prev: &mut [f64],
    out: &mut [ElementSolution],
    mut modify: impl FnMut(usize, &ElementInput, ElementSolution) -> ElementSolution,
) -> Result<BladeLoads, AeroError> {
    let c = turbine.constants();
    let fr = blade_frame(turbine.tilt_rad, turbine.cone_rad, yaw_rad, psi_rad);
    let cc = turbine.cone_rad.cos();
    let bl = &turbine.blade;
    let mut loads = BladeLoads::default();
    for i in 0..bl.len() {
        let s = bl.r_m[i];
        let p = [s * fr.b[0], s * fr.b[1], s * fr.b[2]];
        let v = wind(i, p[1], turbine.hub_height_m + p[2])?;
        let input = ElementInput {
            vx_m_s: dot(v, fr.m),
            vy_m_s: omega_rad_s * s * cc - dot(v, fr.e_t),
            r_m: s,
            chord_m: bl.chord_m[i],
            theta_rad: bl.twist_rad[i] + pitch_rad,
        };
        let prev = phi_prev[i];
        let sol = solve_element(
            &c,
            &input,
            bl.polar(i),
            if prev.is_finite() { Some(prev) } else { None },
        );
        phi_prev[i] = sol.phi_rad;
        let sol = modify(i, &input, sol);
        out[i] = sol;
        loads.counts.add(sol.status);
        let w = weights_m[i];
        let arm = s - turbine.hub_radius_m;
        loads.flap_moment_n_m += w * sol.fn_n_per_m * arm;
        loads.edge_moment_n_m += w * sol.ft_n_per_m * arm;
        loads.tangential_force_n += w * sol.ft_n_per_m;
        let mut f = [0.0; 3];
        for k in 0..3 {
            f[k] = w * (sol.fn_n_per_m * fr.m[k] + sol.ft_n_per_m * fr.e_t[k]);
            loads.force_n[k] += f[k];
        }
        let mo = cross(p, f);
        for k in 0..3 {
            loads.moment_n_m[k] += mo[k];
        }
    }
    Ok(loads)
}

/// A steady operating point: uniform wind along x, constant rotor speed and pitch.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OperatingPoint {
    /// Hub-height wind speed, m/s.
    pub wind_speed_m_s: f64,
    /// Rotor speed, rpm.
    pub rotor_speed_rpm: f64,
    /// Collective pitch, rad.
    pub pitch_rad: f64,
}

/// Largest tip-speed ratio an operating point or a table accepts, -: far beyond any rotor's
/// design (2-15 in ROSCO tables), still inside the range where BEM returns numbers.
pub const MAX_TSR: f64 = 30.0;

/// `wind_speed_m_s` must lie in the wind stage's range of `wind.mean_speed_m_s`, [0.1, 100] m/s.
pub fn check_wind_speed(field: &str, wind_speed_m_s: f64) -> Result<(), AeroError> {
    Ok(in_range(field, wind_speed_m_s, 0.1, 100.0, "m/s")?)
}

/// A tip-speed ratio must be finite and in (0, [`MAX_TSR`]].
pub fn check_tsr(field: &str, tsr: f64) -> Result<(), AeroError> {
    if tsr.is_finite() && tsr > 0.0 && tsr <= MAX_TSR {
        Ok(())
    } else {
        Err(ConfigError::out_of_range(field, tsr, &format!("(0, {MAX_TSR}]")).into())
    }
}

impl OperatingPoint {
    /// The operating point at tip-speed ratio `tsr` (rotor speed derived from the rotor radius).
    /// Unchecked; [`OperatingPoint::resolve`] checks its inputs.
    pub fn from_tsr(turbine: &Turbine, wind_speed_m_s: f64, tsr: f64, pitch_rad: f64) -> Self {
        OperatingPoint {
            wind_speed_m_s,
            rotor_speed_rpm: turbine.rpm_for_tsr(tsr, wind_speed_m_s),
            pitch_rad,
        }
    }

    /// The operating point of a front end's arguments, checked like a configuration file: wind
    /// speed in [0.1, 100] m/s (as `wind.mean_speed_m_s`), the rotor speed from `rotor_speed_rpm`
    /// or from `tsr` (not both; default the turbine's) in [1e-3, 100] rpm (as
    /// `turbine.rotor_speed_rpm`), `tsr` in (0, 30], pitch (default the turbine's) in [-30, 90] deg
    /// (as `turbine.pitch_deg`). Errors name the argument, its value and the range.
    pub fn resolve(
        turbine: &Turbine,
        wind_speed_m_s: f64,
        rotor_speed_rpm: Option<f64>,
        tsr: Option<f64>,
        pitch_deg: Option<f64>,
    ) -> Result<OperatingPoint, AeroError> {
        check_wind_speed("wind_speed_m_s", wind_speed_m_s)?;
        let pitch_deg = pitch_deg.unwrap_or(turbine.pitch_rad.to_degrees());
        in_range("pitch_deg", pitch_deg, -30.0, 90.0, "deg")?;
        let rpm = match (rotor_speed_rpm, tsr) {
            (Some(_), Some(_)) => {
                return Err(ConfigError::inconsistent(
                    &["rotor_speed_rpm", "tsr"],
                    "give rotor_speed_rpm or tsr, not both",
                )
                .into());
            }
            (None, Some(x)) => {
                check_tsr("tsr", x)?;
                let rpm = turbine.rpm_for_tsr(x, wind_speed_m_s);
                if crate::turbine::check_rotor_speed_rpm("rotor_speed_rpm", rpm).is_err() {
                    return Err(ConfigError::inconsistent(
                        &["tsr", "wind_speed_m_s"],
                        format!(
                            "tsr = {x} at {wind_speed_m_s} m/s is {rpm} rpm for this rotor: allowed [0.001, 100] rpm (as turbine.rotor_speed_rpm)"
                        ),
                    )
                    .into());
                }
                rpm
            }
            (Some(r), None) => {
                crate::turbine::check_rotor_speed_rpm("rotor_speed_rpm", r)?;
                r
            }
            (None, None) => turbine.rotor_speed_rpm,
        };
        Ok(OperatingPoint {
            wind_speed_m_s,
            rotor_speed_rpm: rpm,
            pitch_rad: pitch_deg.to_radians(),
        })
    }

    fn validate(&self) -> Result<(), AeroError> {
        if !(self.wind_speed_m_s.is_finite() && self.wind_speed_m_s > 0.0) {
            return Err(AeroError::OperatingPoint(format!(
                "wind speed = {} m/s must be positive",
                self.wind_speed_m_s
            )));
        }
        if !(self.rotor_speed_rpm.is_finite() && self.rotor_speed_rpm > 0.0) {
            return Err(AeroError::OperatingPoint(format!(
                "rotor speed = {} rpm must be positive",
                self.rotor_speed_rpm
            )));
        }
        check_pitch(self.pitch_rad)
    }
}

/// Result of a steady operating point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SteadyPoint {
    /// Tip-speed ratio Omega R / V, -.
    pub tsr: f64,
    /// Power coefficient, -.
    pub cp: f64,
    /// Thrust coefficient, -.
    pub ct: f64,
    /// Torque coefficient Q / (q A R), -.
    pub cq: f64,
    /// Aerodynamic power, W.
    pub power_w: f64,
    /// Rotor (low-speed-shaft) torque, N m.
    pub torque_n_m: f64,
    /// Rotor thrust, N.
    pub thrust_n: f64,
    /// Element status counts over all blades (and sectors).
    pub status: StatusCounts,
    /// Element radii, m.
    pub r_m: Vec<f64>,
    /// Element solutions of blade 1 at azimuth 0.
    pub elements: Vec<ElementSolution>,
}

/// Number of azimuth sectors a steady point averages: 1 for an untilted rotor (every blade sees
/// the same inflow), 8 otherwise (as CCBlade's `nSector`).
fn sectors(turbine: &Turbine) -> usize {
    if turbine.tilt_rad == 0.0 { 1 } else { 8 }
}

/// Evaluate a steady operating point (uniform inflow).
pub fn steady_point(turbine: &Turbine, op: &OperatingPoint) -> Result<SteadyPoint, AeroError> {
    op.validate()?;
    let weights = turbine
        .blade
        .trapezoid_weights(turbine.hub_radius_m, turbine.tip_radius_m);
    let n = turbine.blade.len();
    let mut phi_prev = vec![f64::NAN; n];
    let mut elements = vec![blank_solution(); n];
    let mut scratch = vec![blank_solution(); n];
    steady_point_with(
        turbine,
        op,
        &weights,
        &mut phi_prev,
        &mut elements,
        &mut scratch,
    )
}

pub(crate) fn blank_solution() -> ElementSolution {
    ElementSolution {
        phi_rad: 0.0,
        alpha_rad: 0.0,
        a: 0.0,
        a_prime: 0.0,
        w_m_s: 0.0,
        cl: 0.0,
        cd: 0.0,
        fn_n_per_m: 0.0,
        ft_n_per_m: 0.0,
        loss_factor: 1.0,
        status: crate::ElementStatus::NoInduction,
    }
}

/// Steady point with caller-provided work arrays (`phi_prev` warm-starts and is updated).
pub(crate) fn steady_point_with(
    turbine: &Turbine,
    op: &OperatingPoint,
    weights: &[f64],
    phi_prev: &mut [f64],
    elements: &mut [ElementSolution],
    scratch: &mut [ElementSolution],
) -> Result<SteadyPoint, AeroError> {
    let v = op.wind_speed_m_s;
    let omega = Turbine::omega_rad_s(op.rotor_speed_rpm);
    let (n_axis, _, _) = rotor_axes(turbine.tilt_rad);
    let ns = sectors(turbine);
    let mut thrust = 0.0;
    let mut torque = 0.0;
    let mut counts = StatusCounts::default();
    for k in 0..ns {
        let psi = 2.0 * std::f64::consts::PI * k as f64 / ns as f64;
        let out: &mut [ElementSolution] = if k == 0 { elements } else { scratch };
        let l = blade_loads(
            turbine,
            weights,
            0.0,
            psi,
            omega,
            op.pitch_rad,
            |_, _, _| Ok([v, 0.0, 0.0]),
            phi_prev,
            out,
            |_, _, s| s,
        )?;
        thrust += dot(l.force_n, n_axis);
        torque += dot(l.moment_n_m, n_axis);
        counts.converged += l.counts.converged;
        counts.fallback += l.counts.fallback;
        counts.no_valid_phi += l.counts.no_valid_phi;
    }
    let b = turbine.n_blades as f64;
    thrust *= b / ns as f64;
    torque *= b / ns as f64;
    if ns == 1 {
        counts.converged *= turbine.n_blades as u32;
        counts.fallback *= turbine.n_blades as u32;
        counts.no_valid_phi *= turbine.n_blades as u32;
    }
    let rr = turbine.rotor_radius_m();
    let q = 0.5 * turbine.rho_kg_m3 * v * v * turbine.swept_area_m2();
    let power = torque * omega;
    Ok(SteadyPoint {
        tsr: omega * rr / v,
        cp: power / (q * v),
        ct: thrust / q,
        cq: torque / (q * rr),
        power_w: power,
        torque_n_m: torque,
        thrust_n: thrust,
        status: counts,
        r_m: turbine.blade.r_m.clone(),
        elements: elements.to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(e: AeroError) -> String {
        e.to_string()
    }

    #[test]
    fn front_end_arguments_are_checked_and_named() {
        let t = Turbine::paper().unwrap();
        // tsr -> rpm by the definition TSR = Omega R / V.
        let op = OperatingPoint::resolve(&t, 10.0, None, Some(7.0), Some(1.0)).unwrap();
        let omega = 7.0 * 10.0 / t.rotor_radius_m();
        assert!((op.rotor_speed_rpm - omega * 60.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
        assert_eq!(op.pitch_rad, 1.0_f64.to_radians());
        let d = OperatingPoint::resolve(&t, 10.0, None, None, None).unwrap();
        assert_eq!(d.rotor_speed_rpm, t.rotor_speed_rpm);
        for (args, name) in [
            ((11.0, None, Some(1e6), None), "tsr"),
            ((11.0, None, Some(f64::NAN), None), "tsr"),
            ((100.0, None, Some(30.0), None), "rotor_speed_rpm"), // 30 * 100 / R: too fast
            ((1e-6, None, None, None), "wind_speed_m_s"),
            ((0.0, None, None, None), "wind_speed_m_s"),
            ((f64::NAN, None, None, None), "wind_speed_m_s"),
            ((11.0, Some(1e4), None, None), "rotor_speed_rpm"),
            ((11.0, Some(f64::NAN), None, None), "rotor_speed_rpm"),
            ((11.0, Some(10.0), Some(5.0), None), "not both"),
            ((11.0, None, None, Some(f64::NAN)), "pitch_deg"),
        ] {
            let (v, rpm, tsr, pitch) = args;
            let e = field_of(OperatingPoint::resolve(&t, v, rpm, tsr, pitch).unwrap_err());
            assert!(e.contains(name), "{args:?}: {e}");
        }
    }

    #[test]
    fn table_arguments_are_checked_like_a_point() {
        let t = Turbine::paper().unwrap();
        let e = crate::performance_table(&t, 0.0, &[5.0], &[0.0]).unwrap_err();
        assert!(e.to_string().contains("wind_speed_m_s"), "{e}");
        let e = crate::performance_table(&t, 11.0, &[5.0], &[0.0, f64::NAN]).unwrap_err();
        assert!(e.to_string().contains("pitch_deg[1]"), "{e}");
        let e = crate::performance_table(&t, 11.0, &[5.0, 1e9], &[0.0]).unwrap_err();
        assert!(e.to_string().contains("tsr[1]"), "{e}");
        assert_eq!(
            windtrain_core::HasKind::kind(&e),
            windtrain_core::ErrorKind::Input
        );
    }
}
