//! Does the wind field fit the run? Checked once before a time march (not in the paper; the
//! checks are listed in docs/model.md, "What a rotor run checks of its wind field").
//!
//! - Space: every point the rotor queries (each blade element at every azimuth, with cone and
//!   tilt, and the hub point) must lie inside the field's grid. A gridded field clamps queries
//!   outside it to the edge value, which would give a blade tip off the grid the wind of the
//!   edge row: an error names the field and the missing extent. Tower points of a `.bts` file are
//!   not counted (the rotor never reads them).
//! - Time: the run reads t = start .. start + duration. A field covers nt dt when periodic
//!   (windtrain's synthesis, TurbSim file ID 8) and (nt - 1) dt when not (ID 7). A run past that
//!   would repeat the field (and join the last step of a non-periodic field to its first): an
//!   error, unless `aero.wind_wrap = true`, when the run goes on and carries a warning.
//!
//! Velocities themselves are bounded where a field is made: the `.bts` reader refuses decoded
//! values beyond 150 m/s, user fluctuations beyond 150 m/s are refused, and the march refuses a
//! non-finite inflow at the element that met it.

use windtrain_core::{Inflow, InflowExtent};

use crate::{AeroError, AeroRunConfig, Turbine};

/// Slack on the grid edges, m: `.bts` grids are stored in f32 (about 1e-5 m relative at 100 m)
/// and a rotor exactly as wide as the grid must pass.
const SPACE_TOLERANCE_M: f64 = 1e-3;

/// The rectangle the rotor's queries fill: [y_min, y_max], [z_min, z_max], m. With the blade axis
/// b = cos(cone) e_r - sin(cone) n (`rotor.rs`), an element at span s sits at
/// y = -s cos(cone) sin(psi) and z = H + s (cos(cone) cos(tilt) cos(psi) + sin(cone) sin(tilt));
/// both are linear in s, so the outermost element bounds them over all azimuths.
pub fn rotor_query_box_m(turbine: &Turbine) -> ([f64; 2], [f64; 2]) {
    rotor_query_box_yawed_m(turbine, 0.0)
}

/// [`rotor_query_box_m`] of the rotor yawed by `yaw_rad` about the vertical: z is unchanged; the
/// unyawed blade axis b0 = (b_x, b_y) turns into y = s (b_x sin(yaw) + b_y cos(yaw)), with
/// b_x = cos(cone) sin(tilt) cos(psi) - sin(cone) cos(tilt) and b_y = -cos(cone) sin(psi), whose
/// largest magnitude over psi is at most
/// s (cos(cone) sqrt(sin^2(tilt) sin^2(yaw) + cos^2(yaw)) + sin(cone) cos(tilt) |sin(yaw)|)
/// (exactly s cos(cone) at yaw 0).
pub fn rotor_query_box_yawed_m(turbine: &Turbine, yaw_rad: f64) -> ([f64; 2], [f64; 2]) {
    let s = turbine.blade.r_m.iter().cloned().fold(0.0_f64, f64::max);
    let (sc, cc) = turbine.cone_rad.sin_cos();
    let (st, ct) = turbine.tilt_rad.sin_cos();
    let h = turbine.hub_height_m;
    let y = if yaw_rad == 0.0 {
        s * cc
    } else {
        let (sg, cg) = yaw_rad.sin_cos();
        s * (cc * (st * st * sg * sg + cg * cg).sqrt() + (sc * ct * sg).abs())
    };
    let z_mid = s * sc * st;
    let z_half = s * cc * ct;
    (
        [-y, y],
        [(h + z_mid - z_half).min(h), (h + z_mid + z_half).max(h)],
    )
}

/// Check that `inflow` covers the rotor of `turbine` and the time of `run`. Returns the warnings
/// of an allowed wrap (empty when the field fits); errors name the field and what is missing.
pub fn check_inflow(
    turbine: &Turbine,
    inflow: &dyn Inflow,
    run: &AeroRunConfig,
) -> Result<Vec<String>, AeroError> {
    let Some(ext) = inflow.extent() else {
        return Ok(Vec::new());
    };
    check_space(turbine, run.yaw_misalignment_rad, &ext)?;
    check_time(run, &ext)
}

fn check_space(turbine: &Turbine, yaw_rad: f64, ext: &InflowExtent) -> Result<(), AeroError> {
    let (y, z) = rotor_query_box_yawed_m(turbine, yaw_rad);
    let mut missing = Vec::new();
    let tol = SPACE_TOLERANCE_M;
    if y[0] < ext.y_range_m[0] - tol || y[1] > ext.y_range_m[1] + tol {
        missing.push(format!(
            "laterally the rotor reaches y = {:.3} .. {:.3} m but the grid spans {:.3} .. {:.3} m",
            y[0], y[1], ext.y_range_m[0], ext.y_range_m[1]
        ));
    }
    if z[0] < ext.z_range_m[0] - tol || z[1] > ext.z_range_m[1] + tol {
        missing.push(format!(
            "vertically the rotor reaches z = {:.3} .. {:.3} m (hub {} m) but the grid spans \
             {:.3} .. {:.3} m",
            z[0], z[1], turbine.hub_height_m, ext.z_range_m[0], ext.z_range_m[1]
        ));
    }
    if missing.is_empty() {
        return Ok(());
    }
    Err(AeroError::WindDoesNotFit {
        field: ext.source.clone(),
        message: format!(
            "the wind grid does not cover the rotor of {} (outermost element at {:.3} m, cone and \
             tilt included): {}; points outside would get the edge values. Use a field whose grid \
             covers the rotor (tower points aside), or a turbine with that hub height",
            turbine.name,
            turbine.blade.r_m.iter().cloned().fold(0.0_f64, f64::max),
            missing.join("; ")
        ),
    })
}

fn check_time(run: &AeroRunConfig, ext: &InflowExtent) -> Result<Vec<String>, AeroError> {
    let steps = (run.duration_s / run.dt_s).round();
    let (t0, t1) = (run.start_time_s, run.start_time_s + steps * run.dt_s);
    let d = ext.duration_s;
    // For messages: the f32 time step of a .bts gives 3.9000000581 s; microseconds are plenty.
    let short = |x: f64| (x * 1e6).round() / 1e6;
    // Round-off only: the run's last time is a product of f64 steps.
    if t1 <= d * (1.0 + 1e-12) + 1e-9 {
        return Ok(Vec::new());
    }
    let kind = if ext.periodic {
        "periodic"
    } else {
        "non-periodic (TurbSim file ID 7)"
    };
    let what = format!(
        "the {kind} wind field covers {} s but the run reads t = {} .. {} s, past its end",
        short(d),
        short(t0),
        short(t1)
    );
    if !run.wind_wrap {
        return Err(AeroError::WindDoesNotFit {
            field: ext.source.clone(),
            message: format!(
                "{what}; give a field of at least {} s, shorten the run, or set \
                 aero.wind_wrap = true to repeat the field in time (recorded as a warning)",
                short(t1)
            ),
        });
    }
    let repeats = if d > 0.0 { t1 / d } else { f64::INFINITY };
    let seam = if ext.periodic {
        ""
    } else {
        "; each repeat joins the last step to the first (a jump: the file is not periodic)"
    };
    Ok(vec![format!(
        "{}: {what}; it is wrapped in time (aero.wind_wrap = true), read {repeats:.2} times over{seam}",
        ext.source
    )])
}
