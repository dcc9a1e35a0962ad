//! The steady operating point each case starts from (issue 19): the rotor speed and collective
//! pitch that the case's controller holds in a steady, uniform wind of the bin's speed, from the
//! rotor stage's steady solver ([`windtrain_aero::steady_point`]) and the controller's schedule.
//! The controlled march starts its controller in steady state at that point and the generator
//! torque in equilibrium with the aerodynamic torque there (`windtrain_aero::simulate`), so a
//! case begins near its operating point instead of swinging up from fine pitch.
//!
//! - `fixed-speed-pitch` (the paper turbine): the speed is the turbine's; the pitch is the
//!   fine (minimum) pitch where the steady electrical power `eta P_aero(V, beta)` is at most the
//!   held power, else the pitch on the feathering branch where it equals it (bisection: power
//!   falls with pitch there).
//! - `variable-speed` (ROSCO `DISCON.IN`): generator speed `lambda_opt V / R N` held between
//!   `VS_MinOMSpd` and `VS_RefSpd`, pitch the minimum (`PC_FinePit`, or `PS_BldPitchMin` at V);
//!   where that point exceeds the rated aerodynamic power `VS_RtPwr / (VS_GenEff eta_gb)`, the
//!   speed is `PC_RefSpd` and the pitch the one that gives the rated power.
//! - `prescribed`: nothing to set.
//!
//! The inflow of a case is sheared and turbulent, so the point is the one of its mean; what is
//! left of the start settles well within the default 30 s transient.

use windtrain_aero::control::RoscoParams;
use windtrain_aero::{AeroError, ControlMode, OperatingPoint, Turbine, steady_point};
use windtrain_study::StudyError;
use windtrain_study::scenario::Scenario;

/// The rotor speed and pitch a case starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartPoint {
    /// Rotor speed, rpm.
    pub rotor_speed_rpm: f64,
    /// Collective pitch, deg.
    pub pitch_deg: f64,
}

/// Steady aerodynamic power of `turbine` at wind `v_m_s`, speed `rpm` and pitch `pitch_rad`, W.
fn power_w(turbine: &Turbine, v_m_s: f64, rpm: f64, pitch_rad: f64) -> Result<f64, AeroError> {
    let op = OperatingPoint {
        wind_speed_m_s: v_m_s,
        rotor_speed_rpm: rpm,
        pitch_rad,
    };
    Ok(steady_point(turbine, &op)?.power_w)
}

/// The pitch in [`lo`, `hi`] rad where the steady aerodynamic power is `target_w` (bisection on
/// the feathering branch, where the power falls with pitch), to 1e-6 rad; `lo` when the power
/// there is already at most the target, `hi` when even `hi` gives more.
fn pitch_for_power(
    turbine: &Turbine,
    v_m_s: f64,
    rpm: f64,
    target_w: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, AeroError> {
    if power_w(turbine, v_m_s, rpm, lo)? <= target_w {
        return Ok(lo);
    }
    if power_w(turbine, v_m_s, rpm, hi)? > target_w {
        return Ok(hi);
    }
    let (mut a, mut b) = (lo, hi);
    while b - a > 1e-6 {
        let m = 0.5 * (a + b);
        if power_w(turbine, v_m_s, rpm, m)? > target_w {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(0.5 * (a + b))
}

/// The steady start of `scenario`'s controller in a uniform wind `v_m_s` (module doc); None for
/// prescribed speed and pitch.
pub fn steady_start(scenario: &Scenario, v_m_s: f64) -> Result<Option<StartPoint>, StudyError> {
    let cc = &scenario.aero.control;
    if cc.mode == ControlMode::Prescribed {
        return Ok(None);
    }
    let turbine = scenario.stage_configs()?.turbine;
    let Some(d) = turbine.drivetrain.clone() else {
        // The rotor stage refuses the run with its own message; nothing to start from.
        return Ok(None);
    };
    let to_deg = |b: f64| b.to_degrees();
    if cc.mode == ControlMode::FixedSpeedPitch {
        let f = &cc.fixed_speed;
        let rpm = turbine.rotor_speed_rpm;
        let rated = if f.rated_power_w > 0.0 {
            f.rated_power_w
        } else {
            d.rated_power_w
        };
        let eta = d.gearbox_efficiency * d.generator_efficiency;
        let b = pitch_for_power(
            &turbine,
            v_m_s,
            rpm,
            rated / eta,
            f.min_pitch_deg.to_radians(),
            f.max_pitch_deg.to_radians(),
        )?;
        return Ok(Some(StartPoint {
            rotor_speed_rpm: rpm,
            pitch_deg: to_deg(b),
        }));
    }
    let discon = if cc.discon == "nrel5mw" {
        windtrain_aero::discon::Discon::nrel5mw()?
    } else {
        windtrain_aero::discon::Discon::read(std::path::Path::new(&cc.discon))?
    };
    let p = RoscoParams::from_discon(&discon)?;
    let n = d.gearbox_ratio;
    let rad_s_to_rpm = 30.0 / std::f64::consts::PI;
    let w_gen = (p.vs_tsr_opt * v_m_s / p.we_blade_radius_m * n).clamp(
        p.vs_min_om_spd_rad_s,
        p.vs_ref_spd_rad_s.max(p.vs_min_om_spd_rad_s),
    );
    let min_pitch = if p.ps_mode {
        windtrain_aero::control::blocks::interp(
            &p.ps_wind_speeds_m_s,
            &p.ps_bld_pitch_min_rad,
            v_m_s,
        )
        .max(p.pc_fine_pit_rad)
    } else {
        p.pc_fine_pit_rad
    };
    let rated_aero_w = p.vs_rt_pwr_w / (p.vs_gen_eff * d.gearbox_efficiency);
    let rpm = w_gen / n * rad_s_to_rpm;
    if power_w(&turbine, v_m_s, rpm, min_pitch)? <= rated_aero_w {
        return Ok(Some(StartPoint {
            rotor_speed_rpm: rpm,
            pitch_deg: to_deg(min_pitch),
        }));
    }
    let rpm = p.pc_ref_spd_rad_s / n * rad_s_to_rpm;
    let b = pitch_for_power(
        &turbine,
        v_m_s,
        rpm,
        rated_aero_w,
        min_pitch,
        p.pc_max_pit_rad,
    )?;
    Ok(Some(StartPoint {
        rotor_speed_rpm: rpm,
        pitch_deg: to_deg(b),
    }))
}

/// Set `scenario`'s initial rotor speed and pitch (`aero.control.initial_*`) to its steady
/// start in wind `v_m_s`, where the scenario does not give them itself.
pub fn set_steady_start(scenario: &mut Scenario, v_m_s: f64) -> Result<(), StudyError> {
    let Some(p) = steady_start(scenario, v_m_s)? else {
        return Ok(());
    };
    let cc = &mut scenario.aero.control;
    if cc.initial_rotor_speed_rpm.is_none() && cc.mode == ControlMode::VariableSpeed {
        cc.initial_rotor_speed_rpm = Some(p.rotor_speed_rpm);
    }
    if cc.initial_pitch_deg.is_none() {
        cc.initial_pitch_deg = Some(p.pitch_deg);
    }
    Ok(())
}
