//! The variable-speed, variable-pitch baseline controller with ROSCO's structure and its
//! `DISCON.IN` gains (Abbas et al. 2022, WES 7, 53-73, "A reference open-source controller for
//! fixed and floating offshore wind turbines"), for the modes windtrain supports:
//!
//! - generator speed measured through a first-order low-pass filter (`F_LPFCornerFreq`);
//! - torque, `VS_ControlMode = 1`: region 1.5 PI on `VS_MinOMSpd` (limits `VS_MinTq` ..
//!   `VS_Rgn2K VS_MinOMSpd^2`), region 2 `VS_Rgn2K w^2`, region 2.5 PI on `VS_RefSpd` (limits
//!   `VS_Rgn2K VS_RefSpd^2` .. `VS_ArSatTq`), region 3 constant power `VS_RtPwr / (eff w)` or
//!   constant torque `VS_RtTq` (`VS_ConstPower`), region 3 when the pitch command exceeds
//!   `PC_MinPit + PC_Switch`;
//! - torque, `VS_ControlMode = 2`: TSR tracking, speed reference `VS_TSRopt U / WE_BladeRadius`
//!   times `WE_GearboxRatio`, low-pass filtered (`F_VSRefSpdCornerFreq`), floored at `VS_MinOMSpd`,
//!   held between `VS_MinOMSpd` and `VS_RefSpd` (as ROSCO 2.4-2.8 did; later versions comment the
//!   upper bound out, which with the shipped NREL 5 MW gains lets the torque fall to `VS_MinTq`
//!   above rated in this loop), PI (`VS_KP`, `VS_KI`) between `VS_MinTq` and the constant-power
//!   (or rated) torque. The wind speed estimate U is the true rotor-average downwind wind (no
//!   estimator is modelled, whatever `WE_Mode` says);
//! - torque saturated at `VS_MaxTq` and rate-limited at `VS_MaxRat`;
//! - pitch, `PC_ControlMode = 1`: PI on `PC_RefSpd - w_f`, gains interpolated in `PC_GS_*` at the
//!   last pitch command, between the minimum pitch (`PC_FinePit`, or the `PS_BldPitchMin` table
//!   against the low-pass filtered wind, `F_WECornerFreq`, when `PS_Mode = 1`) and `PC_MaxPit`,
//!   rate-limited at `PC_MinRat`/`PC_MaxRat`, then held in the hardware limits `PC_MinPit` ..
//!   `PC_MaxPit`; `PC_ControlMode = 0` holds `PC_FinePit`;
//! - setpoint smoothing (`SS_Mode = 1`, `SS_VSGain`, `SS_PCGain`, `F_SSCornerFreq`).
//!
//! Every other mode switch must be 0 (off), or the file is rejected naming the entry.

use crate::AeroError;
use crate::control::blocks::{LowPass, Pi, bound, interp, rate_limit};
use crate::discon::Discon;

/// Mode switches that must be 0 (features windtrain does not model).
const MUST_BE_OFF: [&str; 19] = [
    "IPC_ControlMode",
    "VS_FBP",
    "Y_ControlMode",
    "PRC_Mode",
    "SU_Mode",
    "SD_Mode",
    "Fl_Mode",
    "TD_Mode",
    "TRA_Mode",
    "Flp_Mode",
    "OL_Mode",
    "PA_Mode",
    "PF_Mode",
    "AWC_Mode",
    "Ext_Mode",
    "ZMQ_Mode",
    "CC_Mode",
    "StC_Mode",
    "F_NumNotchFilts",
];

/// The `DISCON.IN` entries windtrain honours, in ROSCO's units (generator speeds and torques on
/// the high-speed shaft).
#[derive(Debug, Clone, PartialEq)]
pub struct RoscoParams {
    /// `VS_ControlMode` (1: k w^2 with PI transitions, 2: TSR tracking).
    pub vs_control_mode: i64,
    /// `VS_ConstPower`: constant power (true) or constant torque above rated.
    pub vs_const_power: bool,
    /// `PC_ControlMode` (0: fine pitch, 1: PI pitch).
    pub pc_control_mode: i64,
    /// `SS_Mode`: setpoint smoothing.
    pub ss_mode: bool,
    /// `PS_Mode`: minimum pitch from `PS_BldPitchMin` against the wind estimate.
    pub ps_mode: bool,
    /// `F_LPFCornerFreq`, rad/s.
    pub f_lpf_corner_rad_s: f64,
    /// `F_SSCornerFreq`, rad/s.
    pub f_ss_corner_rad_s: f64,
    /// `F_WECornerFreq`, rad/s.
    pub f_we_corner_rad_s: f64,
    /// `F_VSRefSpdCornerFreq`, rad/s.
    pub f_vs_ref_corner_rad_s: f64,
    /// `PC_GS_angles`, rad.
    pub pc_gs_angles_rad: Vec<f64>,
    /// `PC_GS_KP`, s.
    pub pc_gs_kp_s: Vec<f64>,
    /// `PC_GS_KI`, -.
    pub pc_gs_ki: Vec<f64>,
    /// `PC_MaxPit`, rad.
    pub pc_max_pit_rad: f64,
    /// `PC_MinPit`, rad.
    pub pc_min_pit_rad: f64,
    /// `PC_MaxRat`, rad/s.
    pub pc_max_rat_rad_s: f64,
    /// `PC_MinRat`, rad/s.
    pub pc_min_rat_rad_s: f64,
    /// `PC_RefSpd`, generator rad/s.
    pub pc_ref_spd_rad_s: f64,
    /// `PC_FinePit`, rad.
    pub pc_fine_pit_rad: f64,
    /// `PC_Switch`, rad.
    pub pc_switch_rad: f64,
    /// `VS_GenEff`, fraction (the file gives %).
    pub vs_gen_eff: f64,
    /// `VS_ArSatTq`, N m.
    pub vs_ar_sat_tq_n_m: f64,
    /// `VS_MaxRat`, N m/s.
    pub vs_max_rat_n_m_s: f64,
    /// `VS_MaxTq`, N m.
    pub vs_max_tq_n_m: f64,
    /// `VS_MinTq`, N m.
    pub vs_min_tq_n_m: f64,
    /// `VS_MinOMSpd`, generator rad/s.
    pub vs_min_om_spd_rad_s: f64,
    /// `VS_Rgn2K`, N m s^2/rad^2.
    pub vs_rgn2k: f64,
    /// `VS_RtPwr` (electrical), W.
    pub vs_rt_pwr_w: f64,
    /// `VS_RtTq`, N m.
    pub vs_rt_tq_n_m: f64,
    /// `VS_RefSpd`, generator rad/s.
    pub vs_ref_spd_rad_s: f64,
    /// `VS_KP` (first gain), N m s/rad.
    pub vs_kp: f64,
    /// `VS_KI` (first gain), N m/rad.
    pub vs_ki: f64,
    /// `VS_TSRopt`, -.
    pub vs_tsr_opt: f64,
    /// `SS_VSGain`, -.
    pub ss_vs_gain: f64,
    /// `SS_PCGain`, -.
    pub ss_pc_gain: f64,
    /// `PS_WindSpeeds`, m/s.
    pub ps_wind_speeds_m_s: Vec<f64>,
    /// `PS_BldPitchMin`, rad.
    pub ps_bld_pitch_min_rad: Vec<f64>,
    /// `WE_BladeRadius`, m.
    pub we_blade_radius_m: f64,
    /// `WE_GearboxRatio`, -.
    pub we_gearbox_ratio: f64,
}

impl RoscoParams {
    /// Take the supported entries from `d`; an unsupported mode is an error naming the entry.
    pub fn from_discon(d: &Discon) -> Result<RoscoParams, AeroError> {
        let bad = |name: &str, v: i64, allowed: &str| {
            AeroError::parse(
                &d.file,
                d.line(name),
                format!("{name} = {v} is not supported by windtrain (supported: {allowed})"),
            )
        };
        for name in MUST_BE_OFF {
            let v = d.mode(name)?;
            if v != 0 {
                return Err(bad(name, v, "0"));
            }
        }
        let vs = d.mode("VS_ControlMode")?;
        if vs != 1 && vs != 2 {
            return Err(bad(
                "VS_ControlMode",
                vs,
                "1 (k omega^2) or 2 (TSR tracking)",
            ));
        }
        let pc = d.mode("PC_ControlMode")?;
        if pc != 0 && pc != 1 {
            return Err(bad("PC_ControlMode", pc, "0 or 1"));
        }
        let lpf = d.mode("F_LPFType")?;
        if lpf != 1 {
            return Err(bad("F_LPFType", lpf, "1 (first-order)"));
        }
        let flag = |name: &str| -> Result<bool, AeroError> {
            match d.mode(name)? {
                0 => Ok(false),
                1 => Ok(true),
                v => Err(bad(name, v, "0 or 1")),
            }
        };
        let first = |name: &str| -> Result<f64, AeroError> {
            d.numbers(name)?.first().copied().ok_or_else(|| {
                AeroError::parse(&d.file, d.line(name), format!("entry `{name}` is empty"))
            })
        };
        let ps_n = "PS_BldPitchMin_N";
        let p = RoscoParams {
            vs_control_mode: vs,
            vs_const_power: flag("VS_ConstPower")?,
            pc_control_mode: pc,
            ss_mode: flag("SS_Mode")?,
            ps_mode: flag("PS_Mode")?,
            f_lpf_corner_rad_s: d.number("F_LPFCornerFreq")?,
            f_ss_corner_rad_s: d.number("F_SSCornerFreq")?,
            f_we_corner_rad_s: d.number("F_WECornerFreq")?,
            f_vs_ref_corner_rad_s: d.number("F_VSRefSpdCornerFreq")?,
            pc_gs_angles_rad: d.table("PC_GS_angles", "PC_GS_n")?,
            pc_gs_kp_s: d.table("PC_GS_KP", "PC_GS_n")?,
            pc_gs_ki: d.table("PC_GS_KI", "PC_GS_n")?,
            pc_max_pit_rad: d.number("PC_MaxPit")?,
            pc_min_pit_rad: d.number("PC_MinPit")?,
            pc_max_rat_rad_s: d.number("PC_MaxRat")?,
            pc_min_rat_rad_s: d.number("PC_MinRat")?,
            pc_ref_spd_rad_s: d.number("PC_RefSpd")?,
            pc_fine_pit_rad: d.number("PC_FinePit")?,
            pc_switch_rad: d.number("PC_Switch")?,
            vs_gen_eff: d.number("VS_GenEff")? / 100.0,
            vs_ar_sat_tq_n_m: d.number("VS_ArSatTq")?,
            vs_max_rat_n_m_s: d.number("VS_MaxRat")?,
            vs_max_tq_n_m: d.number("VS_MaxTq")?,
            vs_min_tq_n_m: d.number("VS_MinTq")?,
            vs_min_om_spd_rad_s: d.number("VS_MinOMSpd")?,
            vs_rgn2k: d.number("VS_Rgn2K")?,
            vs_rt_pwr_w: d.number("VS_RtPwr")?,
            vs_rt_tq_n_m: d.number("VS_RtTq")?,
            vs_ref_spd_rad_s: d.number("VS_RefSpd")?,
            vs_kp: first("VS_KP")?,
            vs_ki: first("VS_KI")?,
            vs_tsr_opt: d.number("VS_TSRopt")?,
            ss_vs_gain: d.number("SS_VSGain")?,
            ss_pc_gain: d.number("SS_PCGain")?,
            ps_wind_speeds_m_s: d.table("PS_WindSpeeds", ps_n)?,
            ps_bld_pitch_min_rad: d.table("PS_BldPitchMin", ps_n)?,
            we_blade_radius_m: d.number("WE_BladeRadius")?,
            we_gearbox_ratio: d.number("WE_GearboxRatio")?,
        };
        p.check(d)?;
        Ok(p)
    }

    /// Range checks naming the entry, its value and the allowed range (every number is finite:
    /// the reader rejects NaN and infinity).
    fn check(&self, d: &Discon) -> Result<(), AeroError> {
        let pos = [
            ("F_LPFCornerFreq", self.f_lpf_corner_rad_s),
            ("F_SSCornerFreq", self.f_ss_corner_rad_s),
            ("F_WECornerFreq", self.f_we_corner_rad_s),
            ("F_VSRefSpdCornerFreq", self.f_vs_ref_corner_rad_s),
            ("PC_MaxRat", self.pc_max_rat_rad_s),
            ("PC_RefSpd", self.pc_ref_spd_rad_s),
            ("VS_GenEff", self.vs_gen_eff),
            ("VS_MaxRat", self.vs_max_rat_n_m_s),
            ("VS_MaxTq", self.vs_max_tq_n_m),
            ("VS_RtPwr", self.vs_rt_pwr_w),
            ("VS_RtTq", self.vs_rt_tq_n_m),
            ("VS_RefSpd", self.vs_ref_spd_rad_s),
            ("VS_TSRopt", self.vs_tsr_opt),
            ("WE_BladeRadius", self.we_blade_radius_m),
            ("WE_GearboxRatio", self.we_gearbox_ratio),
        ];
        for (name, v) in pos {
            if v <= 0.0 {
                return Err(AeroError::parse(
                    &d.file,
                    d.line(name),
                    format!("{name} = {v} must be positive"),
                ));
            }
        }
        if self.vs_gen_eff > 1.0 {
            return Err(AeroError::parse(
                &d.file,
                d.line("VS_GenEff"),
                format!(
                    "VS_GenEff = {} % must be in (0, 100] %",
                    self.vs_gen_eff * 100.0
                ),
            ));
        }
        if self.pc_min_rat_rad_s >= 0.0 {
            return Err(AeroError::parse(
                &d.file,
                d.line("PC_MinRat"),
                format!(
                    "PC_MinRat = {} rad/s must be negative",
                    self.pc_min_rat_rad_s
                ),
            ));
        }
        if self.pc_min_pit_rad >= self.pc_max_pit_rad {
            return Err(AeroError::parse(
                &d.file,
                d.line("PC_MaxPit"),
                format!(
                    "PC_MaxPit = {} rad (line {}) must exceed PC_MinPit = {} rad (line {})",
                    self.pc_max_pit_rad,
                    d.line("PC_MaxPit"),
                    self.pc_min_pit_rad,
                    d.line("PC_MinPit")
                ),
            ));
        }
        self.check_pairs(d)?;
        for (name, xs) in [
            ("PC_GS_angles", &self.pc_gs_angles_rad),
            ("PS_WindSpeeds", &self.ps_wind_speeds_m_s),
        ] {
            if xs.windows(2).any(|w| w[1] <= w[0]) {
                return Err(AeroError::parse(
                    &d.file,
                    d.line(name),
                    format!("{name} must increase strictly"),
                ));
            }
        }
        Ok(())
    }
}

/// `lo` (entry `lo_name`) must not exceed `hi` (entry `hi_name`): the controller holds a value
/// between the two. The error names the file, both entries, their values and lines.
fn ordered(
    d: &Discon,
    (lo_name, lo): (&str, f64),
    (hi_name, hi): (&str, f64),
    unit: &str,
) -> Result<(), AeroError> {
    if lo <= hi {
        return Ok(());
    }
    let (ll, hl) = (d.line(lo_name), d.line(hi_name));
    Err(AeroError::parse(
        &d.file,
        ll,
        format!(
            "{lo_name} = {lo} {unit} (line {ll}) exceeds {hi_name} = {hi} {unit} (line {hl}): \
             the controller holds a value between them, so {lo_name} must not exceed {hi_name}"
        ),
    ))
}

impl RoscoParams {
    /// The entries the controller uses as the two ends of one limit, checked together: every
    /// `bound` (clamp) and PI limit of [`RoscoController::step`] gets `lo <= hi` from a file that
    /// passes (reliability review, defect 1: each was valid alone, the pair panicked).
    fn check_pairs(&self, d: &Discon) -> Result<(), AeroError> {
        let nonneg = [
            ("VS_MinOMSpd", self.vs_min_om_spd_rad_s),
            ("VS_Rgn2K", self.vs_rgn2k),
        ];
        for (name, v) in nonneg {
            if v < 0.0 {
                return Err(AeroError::parse(
                    &d.file,
                    d.line(name),
                    format!("{name} = {v} must not be negative"),
                ));
            }
        }
        let max_pit = ("PC_MaxPit", self.pc_max_pit_rad);
        // pitch PI: between the minimum pitch (PC_FinePit, or the PS_BldPitchMin table above it)
        // and PC_MaxPit
        ordered(d, ("PC_FinePit", self.pc_fine_pit_rad), max_pit, "rad")?;
        if self.ps_mode {
            for &b in &self.ps_bld_pitch_min_rad {
                ordered(d, ("PS_BldPitchMin", b), max_pit, "rad")?;
            }
        }
        // speed reference: between VS_MinOMSpd and VS_RefSpd
        ordered(
            d,
            ("VS_MinOMSpd", self.vs_min_om_spd_rad_s),
            ("VS_RefSpd", self.vs_ref_spd_rad_s),
            "rad/s",
        )?;
        // torque: between VS_MinTq and VS_MaxTq (and VS_RtTq for constant torque)
        let min_tq = ("VS_MinTq", self.vs_min_tq_n_m);
        ordered(d, min_tq, ("VS_MaxTq", self.vs_max_tq_n_m), "N m")?;
        if !self.vs_const_power {
            ordered(d, min_tq, ("VS_RtTq", self.vs_rt_tq_n_m), "N m")?;
        }
        if self.vs_control_mode == 1 {
            // region 1.5 PI: VS_MinTq .. VS_Rgn2K VS_MinOMSpd^2; region 2.5 PI: VS_Rgn2K
            // VS_RefSpd^2 .. VS_ArSatTq
            let min_om_tq = self.vs_rgn2k * self.vs_min_om_spd_rad_s.powi(2);
            let max_om_tq = self.vs_rgn2k * self.vs_ref_spd_rad_s.powi(2);
            if self.vs_min_tq_n_m > min_om_tq {
                return Err(self.derived_err(d, "VS_MinTq", "VS_MinOMSpd", min_om_tq));
            }
            if max_om_tq > self.vs_ar_sat_tq_n_m {
                return Err(self.derived_err(d, "VS_ArSatTq", "VS_RefSpd", max_om_tq));
            }
        }
        Ok(())
    }

    /// The mode-1 PI limits built from `VS_Rgn2K x speed^2`: `fixed` must sit on the right side
    /// of `VS_Rgn2K x <speed>^2` = `tq` N m.
    fn derived_err(&self, d: &Discon, fixed: &str, speed: &str, tq: f64) -> AeroError {
        let (fl, sl, kl) = (d.line(fixed), d.line(speed), d.line("VS_Rgn2K"));
        let (rel, v) = if fixed == "VS_MinTq" {
            ("exceeds", self.vs_min_tq_n_m)
        } else {
            ("is below", self.vs_ar_sat_tq_n_m)
        };
        AeroError::parse(
            &d.file,
            fl,
            format!(
                "{fixed} = {v} N m (line {fl}) {rel} VS_Rgn2K x {speed}^2 = {tq} N m (VS_Rgn2K \
                 line {kl}, {speed} line {sl}): VS_ControlMode = 1 holds its torque PI between \
                 the two"
            ),
        )
    }
}

/// Controller state (filters, integrators, last commands).
#[derive(Debug, Clone)]
pub struct RoscoController {
    p: RoscoParams,
    speed_filter: LowPass,
    wind_filter: LowPass,
    vs_ref_filter: LowPass,
    ss_filter: LowPass,
    pitch_pi: Pi,
    torque_pi: Pi,
    below_rated_pi: Pi,
    above_rated_pi: Pi,
    pitch_cmd_rad: f64,
    torque_cmd_n_m: f64,
    last_power_w: f64,
}

impl RoscoController {
    /// Controller started in steady state at generator speed `gen_speed_rad_s`, pitch
    /// `pitch_rad`, generator torque `gen_torque_n_m` and wind estimate `wind_m_s`.
    pub fn new(
        p: RoscoParams,
        gen_speed_rad_s: f64,
        pitch_rad: f64,
        gen_torque_n_m: f64,
        wind_m_s: f64,
    ) -> Self {
        let vs_ref0 = if p.vs_control_mode == 2 {
            p.vs_tsr_opt * wind_m_s / p.we_blade_radius_m * p.we_gearbox_ratio
        } else {
            p.vs_ref_spd_rad_s
        };
        let max_om_tq = p.vs_rgn2k * p.vs_ref_spd_rad_s.powi(2);
        let min_om_tq = p.vs_rgn2k * p.vs_min_om_spd_rad_s.powi(2);
        RoscoController {
            speed_filter: LowPass::new(p.f_lpf_corner_rad_s, gen_speed_rad_s),
            wind_filter: LowPass::new(p.f_we_corner_rad_s, wind_m_s),
            vs_ref_filter: LowPass::new(p.f_vs_ref_corner_rad_s, vs_ref0),
            ss_filter: LowPass::new(p.f_ss_corner_rad_s, 0.0),
            pitch_pi: Pi::new(pitch_rad),
            torque_pi: Pi::new(gen_torque_n_m),
            below_rated_pi: Pi::new(min_om_tq),
            above_rated_pi: Pi::new(max_om_tq),
            pitch_cmd_rad: pitch_rad,
            torque_cmd_n_m: gen_torque_n_m,
            last_power_w: gen_torque_n_m * gen_speed_rad_s * p.vs_gen_eff,
            p,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &RoscoParams {
        &self.p
    }

    /// One controller call after `dt_s`: measured generator speed `gen_speed_rad_s`, rotor-average
    /// wind `wind_m_s`. Returns (generator torque N m, pitch command rad).
    pub fn step(&mut self, gen_speed_rad_s: f64, wind_m_s: f64, dt_s: f64) -> (f64, f64) {
        let p = &self.p;
        let w_f = self.speed_filter.step(gen_speed_rad_s, dt_s).max(1e-6);
        let wind_f = self.wind_filter.step(wind_m_s, dt_s);
        // setpoint smoother (ROSCO SetpointSmoother): shift between torque and pitch references
        let ss = if p.ss_mode {
            let del = ((self.pitch_cmd_rad - self.min_pitch(wind_f)) / 0.524) * p.ss_vs_gain
                - (p.vs_rt_pwr_w - self.last_power_w) / p.vs_rt_pwr_w * p.ss_pc_gain;
            self.ss_filter.step(del * p.pc_ref_spd_rad_s, dt_s)
        } else {
            0.0
        };
        // ---- pitch ----
        let pc_ref = p.pc_ref_spd_rad_s - ss.min(0.0);
        let min_pit = self.min_pitch(wind_f);
        let pitch = if p.pc_control_mode == 1 {
            let kp = interp(&p.pc_gs_angles_rad, &p.pc_gs_kp_s, self.pitch_cmd_rad);
            let ki = interp(&p.pc_gs_angles_rad, &p.pc_gs_ki, self.pitch_cmd_rad);
            let e = pc_ref - w_f;
            let pi = self
                .pitch_pi
                .step(e, kp, ki, min_pit, p.pc_max_pit_rad, dt_s);
            bound(pi, min_pit, p.pc_max_pit_rad)
        } else {
            p.pc_fine_pit_rad
        };
        let pitch = bound(
            rate_limit(
                pitch,
                self.pitch_cmd_rad,
                p.pc_min_rat_rad_s,
                p.pc_max_rat_rad_s,
                dt_s,
            ),
            p.pc_min_pit_rad,
            p.pc_max_pit_rad,
        );
        // ---- torque ----
        let const_pwr_tq = p.vs_rt_pwr_w / p.vs_gen_eff / w_f;
        let max_tq = if p.vs_const_power {
            const_pwr_tq.min(p.vs_max_tq_n_m)
        } else {
            p.vs_rt_tq_n_m
        };
        let vs_ref_raw = if p.vs_control_mode == 2 {
            p.vs_tsr_opt * wind_m_s / p.we_blade_radius_m * p.we_gearbox_ratio
        } else {
            p.vs_ref_spd_rad_s
        };
        // reference held between VS_MinOMSpd and VS_RefSpd (ROSCO 2.4-2.8; see module doc), then
        // lowered by the setpoint smoother above rated
        let vs_ref_f = self.vs_ref_filter.step(vs_ref_raw, dt_s);
        let vs_ref = (bound(vs_ref_f, p.vs_min_om_spd_rad_s, p.vs_ref_spd_rad_s) - ss.max(0.0))
            .max(p.vs_min_om_spd_rad_s);
        let torque = if p.vs_control_mode == 2 {
            // the constant-power torque falls with speed and can drop below VS_MinTq far above
            // rated: the PI's upper limit never goes below its lower one (as the final limit)
            self.torque_pi.step(
                vs_ref - w_f,
                p.vs_kp,
                p.vs_ki,
                p.vs_min_tq_n_m,
                max_tq.max(p.vs_min_tq_n_m),
                dt_s,
            )
        } else {
            let max_om_tq = p.vs_rgn2k * p.vs_ref_spd_rad_s.powi(2);
            let min_om_tq = p.vs_rgn2k * p.vs_min_om_spd_rad_s.powi(2);
            let ar = self.above_rated_pi.step(
                vs_ref - w_f,
                p.vs_kp,
                p.vs_ki,
                max_om_tq,
                p.vs_ar_sat_tq_n_m,
                dt_s,
            );
            let br = self.below_rated_pi.step(
                p.vs_min_om_spd_rad_s - w_f,
                p.vs_kp,
                p.vs_ki,
                p.vs_min_tq_n_m,
                min_om_tq,
                dt_s,
            );
            if self.pitch_cmd_rad >= p.pc_min_pit_rad.max(min_pit) + p.pc_switch_rad {
                if p.vs_const_power {
                    const_pwr_tq
                } else {
                    p.vs_rt_tq_n_m
                }
            } else if ar >= max_om_tq * 1.01 {
                ar
            } else if w_f < p.vs_ref_spd_rad_s && br >= min_om_tq {
                p.vs_rgn2k * w_f * w_f
            } else {
                br
            }
        };
        let torque = bound(
            torque,
            p.vs_min_tq_n_m,
            p.vs_max_tq_n_m.min(max_tq.max(p.vs_min_tq_n_m)),
        );
        let torque = rate_limit(
            torque,
            self.torque_cmd_n_m,
            -p.vs_max_rat_n_m_s,
            p.vs_max_rat_n_m_s,
            dt_s,
        );
        self.pitch_cmd_rad = pitch;
        self.torque_cmd_n_m = torque;
        self.last_power_w = torque * gen_speed_rad_s * p.vs_gen_eff;
        (torque, pitch)
    }

    /// Minimum pitch: `PC_FinePit`, or the `PS_BldPitchMin` table at the filtered wind.
    fn min_pitch(&self, wind_f_m_s: f64) -> f64 {
        let p = &self.p;
        if p.ps_mode {
            interp(&p.ps_wind_speeds_m_s, &p.ps_bld_pitch_min_rad, wind_f_m_s)
                .max(p.pc_fine_pit_rad)
        } else {
            p.pc_fine_pit_rad
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nrel5mw_discon_is_accepted_and_unsupported_modes_named() {
        let d = Discon::nrel5mw().unwrap();
        let p = RoscoParams::from_discon(&d).unwrap();
        assert_eq!(p.vs_control_mode, 2);
        assert!((p.vs_gen_eff - 0.944).abs() < 1e-12);
        let text = crate::discon::NREL5MW_DISCON.replace(
            "0                   ! IPC_ControlMode",
            "1                   ! IPC_ControlMode",
        );
        let d = Discon::parse(&text, "DISCON.IN").unwrap();
        let e = RoscoParams::from_discon(&d).unwrap_err().to_string();
        assert!(
            e.contains("IPC_ControlMode = 1") && e.contains("DISCON.IN:12"),
            "{e}"
        );
        let text = crate::discon::NREL5MW_DISCON.replace(
            "2                   ! VS_ControlMode",
            "3                   ! VS_ControlMode",
        );
        let d = Discon::parse(&text, "DISCON.IN").unwrap();
        let e = RoscoParams::from_discon(&d).unwrap_err().to_string();
        assert!(e.contains("VS_ControlMode = 3"), "{e}");
    }
}
