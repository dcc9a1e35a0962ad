//! Time marching of the rotor through a wind field: B blades turning, each element sampling the
//! inflow at its position and time, quasi-steady BEM induction per element warm-started from the
//! previous step, or Oye's dynamic inflow filter on the induced velocities
//! ([`crate::dynamic_inflow`], as AeroDyn's DBEMT). Produces the hub (low-speed-shaft) torque the
//! gear stage needs (paper section 2.4, eqs. 37-38 at every time step).
//!
//! Yaw misalignment (`AeroRunConfig::yaw_misalignment_rad`, gamma): the rotor axes are turned
//! about the vertical by gamma (`crate::rotor`); each element samples the wind at its yawed lateral
//! and vertical position (its downwind offset is neglected, as that of cone and tilt), the inflow
//! is projected on the yawed element frame (axial `V . m`; the in-plane cross-flow enters the
//! tangential inflow through `V . e_t` and so varies with azimuth), and the quasi-steady axial
//! induction of each element gets the Glauert / Pitt-Peters skewed-wake correction (AeroDyn's
//! `SkewMod = 2`): `a_skew = a [1 + 15 pi / 32 tan(chi / 2) (r / R) sin(psi)]` with the wake skew
//! `chi = (0.6 a + 1) gamma` (signed), before the loads (and before the Oye filter when dynamic
//! inflow is on). `sin(psi)` is `+1` on the side of the disc the in-plane wind blows towards
//! (the downwind side, deepest in the skewed wake) for `gamma > 0`. At `gamma = 0` none of this
//! runs and the results are bit-identical to the unyawed march.
//!
//! One step is two parts, each its own function: the rotor solution at the step's time, azimuth,
//! speed and pitch (`solve_rotor`), then the record of the step (`AeroTimeSeries::push_step`,
//! `ElementRecord::store`). In a controlled run ([`crate::control`]) the controller is called
//! between them and the rotor-speed degree of freedom `J dOmega/dt = T_aero - i T_gen / eta_gb`
//! is advanced after them. No allocation happens inside the time loop: every output array and
//! work array is allocated before it (`AeroTimeSeries::with_capacity`, `MarchState::new`; the
//! controller at the first step).

use std::f64::consts::PI;

use windtrain_core::Inflow;
use windtrain_core::Progress;

use crate::bem::{ElementSolution, RotorConstants, StatusCounts, loads_with_induced_velocity};
use crate::control::{ControlMode, FixedSpeedController, RoscoController, RoscoParams};
use crate::discon::Discon;
use crate::drivetrain::TwoMass;
use crate::dynamic_inflow::DynamicInflow;
use crate::rotor::{blade_loads, blank_solution, dot, rotor_axes_yawed};
use crate::{AeroError, AeroRunConfig, Drivetrain, ElementStatus, Turbine};
use windtrain_core::Validate;

/// Largest number of no-valid-phi events kept in detail (all are counted).
pub const MAX_EVENTS: usize = 1000;

/// One element for which no valid phi was found.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NoValidPhiEvent {
    /// Time, s.
    pub t_s: f64,
    /// Blade index (0-based).
    pub blade: usize,
    /// Element index (0-based from the root).
    pub element: usize,
    /// Element radius, m.
    pub r_m: f64,
    /// Lateral position, m.
    pub y_m: f64,
    /// Height above ground, m.
    pub z_m: f64,
}

/// Per-element histories, flat arrays indexed `(step * n_blades + blade) * n_elements + element`.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct ElementRecord {
    /// Number of blades.
    pub n_blades: usize,
    /// Elements per blade.
    pub n_elements: usize,
    /// Element radii, m.
    pub r_m: Vec<f64>,
    /// Angle of attack, rad.
    pub alpha_rad: Vec<f64>,
    /// Inflow angle from the rotor plane, rad.
    pub phi_rad: Vec<f64>,
    /// Axial induction, -.
    pub a: Vec<f64>,
    /// Tangential induction, -.
    pub a_prime: Vec<f64>,
    /// Relative speed, m/s.
    pub w_m_s: Vec<f64>,
    /// Lift coefficient, -.
    pub cl: Vec<f64>,
    /// Drag coefficient, -.
    pub cd: Vec<f64>,
    /// Normal force per span, N/m.
    pub fn_n_per_m: Vec<f64>,
    /// Tangential force per span, N/m.
    pub ft_n_per_m: Vec<f64>,
}

/// Time series of the rotor loads.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct AeroTimeSeries {
    /// Inflow time of each sample, s.
    pub time_s: Vec<f64>,
    /// Azimuth of blade 1, rad in [0, 2 pi) (0 = up).
    pub azimuth_rad: Vec<f64>,
    /// Rotor speed, rad/s (constant in a prescribed run; the initial one in a controlled run).
    pub rotor_speed_rad_s: f64,
    /// Rotor speed at each step, rad/s.
    pub rotor_speed_series_rad_s: Vec<f64>,
    /// Collective pitch at each step, rad.
    pub pitch_rad: Vec<f64>,
    /// Rotor-average downwind (x) wind speed, area-weighted over the elements, at each step, m/s
    /// (the free-stream speed a Cp table's tip-speed ratio refers to).
    pub rotor_wind_speed_m_s: Vec<f64>,
    /// Generator torque on the high-speed shaft, N m (controlled runs only, else empty).
    pub generator_torque_n_m: Vec<f64>,
    /// Electrical power `T_gen i Omega_gen eta_gen`, W (controlled runs only, else empty;
    /// OpenFAST `GenPwr`).
    pub electrical_power_w: Vec<f64>,
    /// Generator speed on the high-speed shaft, rad/s (controlled runs only, else empty; OpenFAST
    /// `GenSpeed`; `i Omega` with a rigid shaft).
    pub generator_speed_rad_s: Vec<f64>,
    /// Low-speed-shaft torque between rotor and gearbox, N m (controlled runs only, else empty;
    /// OpenFAST `RotTorq` = `LSShftTq`): the spring and damper torque `K q + C dq/dt` of the
    /// two-mass drivetrain, `T_aero - J_r dOmega/dt` with a rigid shaft ([`crate::drivetrain`]).
    pub shaft_torque_n_m: Vec<f64>,
    /// Aerodynamic torque on the low-speed shaft about the rotor axis, N m (positive driving).
    pub hub_torque_n_m: Vec<f64>,
    /// Rotor thrust along the rotor axis, N (positive downwind).
    pub rotor_thrust_n: Vec<f64>,
    /// Aerodynamic power torque x speed, W.
    pub power_w: Vec<f64>,
    /// Torque of each blade, N m: `blade_torque_n_m[blade][step]`.
    pub blade_torque_n_m: Vec<Vec<f64>>,
    /// Thrust of each blade, N: `blade_thrust_n[blade][step]`.
    pub blade_thrust_n: Vec<Vec<f64>>,
    /// Out-of-plane (flapwise, coned frame: OpenFAST `RootMyc`) aerodynamic root bending moment
    /// of each blade, N m, positive bending downwind: `sum_i w_i Fn_i (r_i - r_root)`,
    /// `[blade][step]`.
    pub blade_root_flap_moment_n_m: Vec<Vec<f64>>,
    /// In-plane (edgewise, coned frame: OpenFAST `RootMxc`) aerodynamic root bending moment of
    /// each blade, N m, positive in the driving sense: `sum_i w_i Ft_i (r_i - r_root)`,
    /// `[blade][step]` (no blade mass or gravity).
    pub blade_root_edge_moment_n_m: Vec<Vec<f64>>,
    /// In-plane hub force along the lateral axis `e_y`, N.
    pub hub_force_y_n: Vec<f64>,
    /// In-plane hub force along the in-plane up axis `e_up`, N.
    pub hub_force_z_n: Vec<f64>,
    /// Hub moment about the lateral axis `e_y` (nodding / tilt moment), N m.
    pub hub_moment_y_n_m: Vec<f64>,
    /// Hub moment about the in-plane up axis `e_up` (yaw moment), N m.
    pub hub_moment_z_n_m: Vec<f64>,
    /// Axial wind speed sampled at the hub centre, m/s.
    pub hub_wind_speed_m_s: Vec<f64>,
    /// Elements solved in the normal region, per step (all blades).
    pub n_converged: Vec<u32>,
    /// Elements solved in a fallback region or without induction, per step.
    pub n_fallback: Vec<u32>,
    /// Elements with no valid phi, per step.
    pub n_no_valid_phi: Vec<u32>,
    /// The first [`MAX_EVENTS`] no-valid-phi elements with time and position.
    pub no_valid_phi_events: Vec<NoValidPhiEvent>,
    /// Per-element histories (only when `record_elements`).
    pub elements: Option<ElementRecord>,
    /// Warnings of the run (e.g. a wind field wrapped in time with `wind_wrap`), each a sentence.
    pub warnings: Vec<String>,
}

impl AeroTimeSeries {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the series is empty.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }
}

impl AeroTimeSeries {
    /// Empty series for `n_blades` blades with room for `n_steps` samples (the only allocation of
    /// the outputs), reserved with `try_reserve_exact`: a memory limit that refuses them is an
    /// error naming the series and `duration_s` / `dt_s`, not an allocation abort.
    pub(crate) fn with_capacity(
        n_blades: usize,
        n_steps: usize,
        omega_rad_s: f64,
    ) -> Result<Self, AeroError> {
        let what = "the rotor time series";
        let fields = ["duration_s", "dt_s"];
        let buf = || windtrain_core::alloc::try_with_capacity::<f64>(n_steps, what, &fields);
        let count = || windtrain_core::alloc::try_with_capacity::<u32>(n_steps, what, &fields);
        let per_blade = || (0..n_blades).map(|_| buf()).collect::<Result<Vec<_>, _>>();
        Ok(AeroTimeSeries {
            time_s: buf()?,
            azimuth_rad: buf()?,
            rotor_speed_rad_s: omega_rad_s,
            rotor_speed_series_rad_s: buf()?,
            pitch_rad: buf()?,
            rotor_wind_speed_m_s: buf()?,
            generator_torque_n_m: Vec::new(),
            electrical_power_w: Vec::new(),
            generator_speed_rad_s: Vec::new(),
            shaft_torque_n_m: Vec::new(),
            hub_torque_n_m: buf()?,
            rotor_thrust_n: buf()?,
            power_w: buf()?,
            blade_torque_n_m: per_blade()?,
            blade_thrust_n: per_blade()?,
            blade_root_flap_moment_n_m: per_blade()?,
            blade_root_edge_moment_n_m: per_blade()?,
            hub_force_y_n: buf()?,
            hub_force_z_n: buf()?,
            hub_moment_y_n_m: buf()?,
            hub_moment_z_n_m: buf()?,
            hub_wind_speed_m_s: buf()?,
            n_converged: count()?,
            n_fallback: count()?,
            n_no_valid_phi: count()?,
            no_valid_phi_events: Vec::with_capacity(MAX_EVENTS),
            elements: None,
            warnings: Vec::new(),
        })
    }

    /// Append one step's rotor loads (time `t_s`, blade-1 azimuth `psi_rad`, speed `omega_rad_s`,
    /// pitch `pitch_rad`) and the hub-centre wind; the torque is checked for finiteness.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn push_step(
        &mut self,
        rotor: &RotorGeometry,
        loads: &StepLoads,
        t_s: f64,
        psi_rad: f64,
        omega_rad_s: f64,
        pitch_rad: f64,
        hub_wind_m_s: [f64; 3],
    ) -> Result<(), AeroError> {
        let n_axis = rotor.n_axis;
        let torque = dot(loads.moment_n_m, n_axis);
        if !torque.is_finite() {
            return Err(AeroError::Unstable(format!(
                "hub torque is not finite at t = {t_s} s; check the inflow and the polars"
            )));
        }
        self.time_s.push(t_s);
        self.azimuth_rad.push(psi_rad.rem_euclid(2.0 * PI));
        self.rotor_speed_series_rad_s.push(omega_rad_s);
        self.pitch_rad.push(pitch_rad);
        self.rotor_wind_speed_m_s.push(loads.rotor_wind_m_s);
        self.hub_torque_n_m.push(torque);
        self.rotor_thrust_n.push(dot(loads.force_n, n_axis));
        self.power_w.push(torque * omega_rad_s);
        self.hub_force_y_n.push(dot(loads.force_n, rotor.e_y));
        self.hub_force_z_n.push(dot(loads.force_n, rotor.e_up));
        self.hub_moment_y_n_m.push(dot(loads.moment_n_m, rotor.e_y));
        self.hub_moment_z_n_m
            .push(dot(loads.moment_n_m, rotor.e_up));
        self.hub_wind_speed_m_s.push(dot(hub_wind_m_s, n_axis));
        self.n_converged.push(loads.counts.converged);
        self.n_fallback.push(loads.counts.fallback);
        self.n_no_valid_phi.push(loads.counts.no_valid_phi);
        Ok(())
    }
}

impl ElementRecord {
    /// Zeroed histories of every element of `turbine` for `n_steps` steps.
    pub(crate) fn new(turbine: &Turbine, n_steps: usize) -> Self {
        let (nb, ne) = (turbine.n_blades, turbine.blade.len());
        let n = n_steps * nb * ne;
        ElementRecord {
            n_blades: nb,
            n_elements: ne,
            r_m: turbine.blade.r_m.clone(),
            alpha_rad: vec![0.0; n],
            phi_rad: vec![0.0; n],
            a: vec![0.0; n],
            a_prime: vec![0.0; n],
            w_m_s: vec![0.0; n],
            cl: vec![0.0; n],
            cd: vec![0.0; n],
            fn_n_per_m: vec![0.0; n],
            ft_n_per_m: vec![0.0; n],
        }
    }

    /// Store the element solutions of step `k`.
    pub(crate) fn store(&mut self, k: usize, sols: &[ElementSolution]) {
        let base = k * self.n_blades * self.n_elements;
        for (j, s) in sols.iter().enumerate() {
            let q = base + j;
            self.alpha_rad[q] = s.alpha_rad;
            self.phi_rad[q] = s.phi_rad;
            self.a[q] = s.a;
            self.a_prime[q] = s.a_prime;
            self.w_m_s[q] = s.w_m_s;
            self.cl[q] = s.cl;
            self.cd[q] = s.cd;
            self.fn_n_per_m[q] = s.fn_n_per_m;
            self.ft_n_per_m[q] = s.ft_n_per_m;
        }
    }
}

/// What stays fixed during a run: the rotor axes, the span weights, the element constants.
#[derive(Debug, Clone)]
pub(crate) struct RotorGeometry {
    /// Trapezoid weights of the elements, m.
    pub weights_m: Vec<f64>,
    /// Rotor axis (downwind), -.
    pub n_axis: [f64; 3],
    /// Lateral axis, -.
    pub e_y: [f64; 3],
    /// In-plane up axis, -.
    pub e_up: [f64; 3],
    /// Constants of the element solution.
    pub consts: RotorConstants,
    /// Area weights `w_i r_i / (B sum_j w_j r_j)` of the rotor-average wind, -.
    pub area_weights: Vec<f64>,
    /// Yaw misalignment of the rotor axis from `+x` about the vertical, rad.
    pub yaw_rad: f64,
}

impl RotorGeometry {
    /// Geometry of `turbine` yawed by `yaw_rad` (positive from `+x` towards `+y`).
    pub(crate) fn new(turbine: &Turbine, yaw_rad: f64) -> Self {
        let (n_axis, e_y, e_up) = rotor_axes_yawed(turbine.tilt_rad, yaw_rad);
        let weights_m = turbine
            .blade
            .trapezoid_weights(turbine.hub_radius_m, turbine.tip_radius_m);
        let wr: Vec<f64> = weights_m
            .iter()
            .zip(&turbine.blade.r_m)
            .map(|(w, r)| w * r)
            .collect();
        let total = wr.iter().sum::<f64>() * turbine.n_blades as f64;
        RotorGeometry {
            area_weights: wr.iter().map(|x| x / total).collect(),
            weights_m,
            n_axis,
            e_y,
            e_up,
            consts: turbine.constants(),
            yaw_rad,
        }
    }
}

/// Work arrays carried from step to step, one slot per (blade, element).
#[derive(Debug, Clone)]
pub(crate) struct MarchState {
    /// Warm-start inflow angles, rad.
    pub phi_prev: Vec<f64>,
    /// Element solutions of the current step.
    pub sols: Vec<ElementSolution>,
    /// Element positions (y, z) of the current step, m.
    pub positions: Vec<[f64; 2]>,
    /// Oye filter states (stepped only when the run asks for dynamic inflow).
    pub inflow_filter: DynamicInflow,
    /// Rotor-mean quasi-steady axial induction of the previous step, -.
    pub a_mean_prev: f64,
}

impl MarchState {
    /// Work arrays for `turbine` stepped at `dt_s` through an inflow of hub mean speed `u0_m_s`.
    pub(crate) fn new(turbine: &Turbine, u0_m_s: f64, dt_s: f64) -> Self {
        let n = turbine.n_blades * turbine.blade.len();
        MarchState {
            phi_prev: vec![f64::NAN; n],
            sols: vec![blank_solution(); n],
            positions: vec![[0.0; 2]; n],
            inflow_filter: DynamicInflow::new(
                turbine.n_blades,
                &turbine.blade.r_m,
                turbine.tip_radius_m,
                u0_m_s,
                dt_s,
            ),
            a_mean_prev: 0.0,
        }
    }
}

/// Summed loads of all blades at one step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StepLoads {
    /// Hub force, global frame, N.
    pub force_n: [f64; 3],
    /// Hub moment about the apex, global frame, N m.
    pub moment_n_m: [f64; 3],
    /// Element status counts over all blades.
    pub counts: StatusCounts,
    /// Rotor-average downwind (x) wind speed, m/s.
    pub rotor_wind_m_s: f64,
}

/// Solve every element of every blade at time `t_s`, blade-1 azimuth `psi1_rad`, rotor speed
/// `omega_rad_s` and collective pitch `pitch_rad`; per-blade torque and thrust and the
/// no-valid-phi events go to `ts`. `dynamic`: filter the induction (Oye); `filtering`: this step
/// advances the filter (false on the first step, which initialises it).
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_rotor(
    turbine: &Turbine,
    rotor: &RotorGeometry,
    state: &mut MarchState,
    inflow: &dyn Inflow,
    t_s: f64,
    psi1_rad: f64,
    omega_rad_s: f64,
    pitch_rad: f64,
    dynamic: bool,
    filtering: bool,
    ts: &mut AeroTimeSeries,
) -> Result<StepLoads, AeroError> {
    let nb = turbine.n_blades;
    let ne = turbine.blade.len();
    let t = t_s;
    state.inflow_filter.begin_step(state.a_mean_prev, filtering);
    let mut out = StepLoads::default();
    let mut a_sum = 0.0;
    for b in 0..nb {
        let psi = psi1_rad + 2.0 * PI * b as f64 / nb as f64;
        let off = b * ne;
        let pos = &mut state.positions[off..off + ne];
        let filter = &mut state.inflow_filter;
        let a_acc = &mut a_sum;
        let u_acc = &mut out.rotor_wind_m_s;
        let yaw = rotor.yaw_rad;
        // skewed-wake factor of the axial induction without `chi`: 15 pi/32 (1/R) sin(psi)
        let skew_k = 15.0 * PI / 32.0 / turbine.tip_radius_m * psi.sin();
        let l = blade_loads(
            turbine,
            &rotor.weights_m,
            yaw,
            psi,
            omega_rad_s,
            pitch_rad,
            |i, y, z| {
                pos[i] = [y, z];
                let v = inflow.velocity(y, z, t);
                if v.iter().all(|c| c.is_finite()) {
                    *u_acc += rotor.area_weights[i] * v[0];
                    Ok(v)
                } else {
                    Err(AeroError::NonFiniteInflow {
                        velocity_m_s: v,
                        t_s: t,
                        y_m: y,
                        z_m: z,
                        blade: b,
                        element: i,
                    })
                }
            },
            &mut state.phi_prev[off..off + ne],
            &mut state.sols[off..off + ne],
            |i, input, s: ElementSolution| {
                *a_acc += s.a;
                if yaw == 0.0 && !dynamic {
                    return s;
                }
                // the skewed-wake axial induction (normal-region elements of a yawed rotor)
                let skewed = (yaw != 0.0 && s.status == ElementStatus::Converged).then(|| {
                    let chi = (0.6 * s.a + 1.0) * yaw;
                    s.a * (1.0 + skew_k * (0.5 * chi).tan() * input.r_m)
                });
                let with_induction = |a: f64| {
                    loads_with_induced_velocity(
                        &rotor.consts,
                        input,
                        turbine.blade.polar(i),
                        a * input.vx_m_s,
                        s.a_prime * input.vy_m_s,
                        s.status,
                        s.loss_factor,
                    )
                };
                let quasi_steady = skewed.map_or(s, with_induction);
                if !dynamic {
                    return quasi_steady;
                }
                let qs = [
                    skewed.unwrap_or(s.a) * input.vx_m_s,
                    s.a_prime * input.vy_m_s,
                ];
                match filter.filter(off + i, i, qs) {
                    None => quasi_steady,
                    Some(w) => loads_with_induced_velocity(
                        &rotor.consts,
                        input,
                        turbine.blade.polar(i),
                        w[0],
                        w[1],
                        s.status,
                        s.loss_factor,
                    ),
                }
            },
        )?;
        for c in 0..3 {
            out.force_n[c] += l.force_n[c];
            out.moment_n_m[c] += l.moment_n_m[c];
        }
        out.counts.converged += l.counts.converged;
        out.counts.fallback += l.counts.fallback;
        out.counts.no_valid_phi += l.counts.no_valid_phi;
        ts.blade_torque_n_m[b].push(dot(l.moment_n_m, rotor.n_axis));
        ts.blade_thrust_n[b].push(dot(l.force_n, rotor.n_axis));
        ts.blade_root_flap_moment_n_m[b].push(l.flap_moment_n_m);
        ts.blade_root_edge_moment_n_m[b].push(l.edge_moment_n_m);
        if l.counts.no_valid_phi > 0 {
            record_no_valid_phi(turbine, state, b, t, ts);
        }
    }
    state.a_mean_prev = a_sum / (nb * ne) as f64;
    Ok(out)
}

/// Append the no-valid-phi elements of blade `b` (up to [`MAX_EVENTS`] in all).
fn record_no_valid_phi(
    turbine: &Turbine,
    state: &MarchState,
    b: usize,
    t_s: f64,
    ts: &mut AeroTimeSeries,
) {
    let ne = turbine.blade.len();
    let off = b * ne;
    for i in 0..ne {
        if state.sols[off + i].status == crate::ElementStatus::NoValidPhi
            && ts.no_valid_phi_events.len() < MAX_EVENTS
        {
            ts.no_valid_phi_events.push(NoValidPhiEvent {
                t_s,
                blade: b,
                element: i,
                r_m: turbine.blade.r_m[i],
                y_m: state.positions[off + i][0],
                z_m: state.positions[off + i][1],
            });
        }
    }
}

/// Run the rotor through `inflow` for `run.duration_s`: at the turbine's rotor speed and pitch
/// (`run.control.mode = prescribed`, the default), or with the rotor speed and/or pitch from a
/// controller ([`crate::control`]).
pub fn simulate(
    turbine: &Turbine,
    inflow: &dyn Inflow,
    run: &AeroRunConfig,
    progress: &Progress,
) -> Result<AeroTimeSeries, AeroError> {
    turbine.validate()?;
    run.validate()?;
    let warnings = crate::inflow_check::check_inflow(turbine, inflow, run)?;
    let mut ts = if run.control.mode != ControlMode::Prescribed {
        simulate_controlled(turbine, inflow, run, progress)?
    } else {
        simulate_prescribed(turbine, inflow, run, progress)?
    };
    ts.warnings = warnings;
    Ok(ts)
}

/// The march at the turbine's prescribed rotor speed and pitch.
fn simulate_prescribed(
    turbine: &Turbine,
    inflow: &dyn Inflow,
    run: &AeroRunConfig,
    progress: &Progress,
) -> Result<AeroTimeSeries, AeroError> {
    let n_steps = (run.duration_s / run.dt_s).round() as usize + 1;
    let omega = Turbine::omega_rad_s(turbine.rotor_speed_rpm);
    let psi0 = run.initial_azimuth_deg.to_radians();
    progress.add_total(n_steps as u64);
    let rotor = RotorGeometry::new(turbine, run.yaw_misalignment_rad);
    let mut state = MarchState::new(turbine, inflow.hub_mean_speed_m_s(), run.dt_s);
    let mut ts = AeroTimeSeries::with_capacity(turbine.n_blades, n_steps, omega)?;
    let mut rec = run
        .record_elements
        .then(|| ElementRecord::new(turbine, n_steps));
    for k in 0..n_steps {
        let t = run.start_time_s + k as f64 * run.dt_s;
        let psi1 = psi0 + omega * (k as f64 * run.dt_s);
        let loads = solve_rotor(
            turbine,
            &rotor,
            &mut state,
            inflow,
            t,
            psi1,
            omega,
            turbine.pitch_rad,
            run.dynamic_inflow,
            run.dynamic_inflow && k > 0,
            &mut ts,
        )?;
        let hub_wind = inflow.velocity(0.0, turbine.hub_height_m, t);
        ts.push_step(&rotor, &loads, t, psi1, omega, turbine.pitch_rad, hub_wind)?;
        if let Some(r) = rec.as_mut() {
            r.store(k, &state.sols);
        }
        progress.advance(1);
        // Every step: a step is at most a few ms (all blade elements of the largest deck), and
        // the check is one relaxed atomic load.
        progress.check()?;
    }
    ts.elements = rec;
    Ok(ts)
}

/// The controller of a controlled run.
enum Controller {
    Rosco(Box<RoscoController>),
    FixedSpeed(Box<FixedSpeedController>),
}

/// The drivetrain of a controlled run: the rigid one-mass model (no `DTTorSpr`) or the two-mass
/// torsional model ([`crate::drivetrain`]).
enum Shaft {
    /// Rigid shaft: the rotor-speed DOF `J dOmega/dt = T_aero - i T_gen eta^-s` (variable speed)
    /// or the prescribed speed (fixed speed).
    Rigid,
    /// Rotor and generator on the torsional spring and damper.
    Flexible(Box<TwoMass>),
}

/// The ROSCO parameters of a variable-speed run: `control.discon` as a path, or (`"nrel5mw"`,
/// the default) the controller file the turbine's deck names, else the shipped NREL 5 MW file.
fn rosco_params(
    cc: &crate::control::ControlConfig,
    d: &Drivetrain,
) -> Result<Option<RoscoParams>, AeroError> {
    if cc.mode != ControlMode::VariableSpeed {
        return Ok(None);
    }
    let discon = match (cc.discon.as_str(), &d.controller_file) {
        ("nrel5mw", Some(f)) => Discon::read(std::path::Path::new(f))?,
        ("nrel5mw", None) => Discon::nrel5mw()?,
        (p, _) => Discon::read(std::path::Path::new(p))?,
    };
    Ok(Some(RoscoParams::from_discon(&discon)?))
}

/// The turbine's drivetrain for control mode `mode`, refused when absent or without the
/// generator degree of freedom a variable-speed run needs.
fn controlled_drivetrain(turbine: &Turbine, mode: ControlMode) -> Result<Drivetrain, AeroError> {
    let d = turbine.drivetrain.clone().ok_or_else(|| {
        AeroError::Turbine(format!(
            "turbine `{}` has no drivetrain data, which control mode {mode:?} needs; give all of \
             [turbine.drivetrain]",
            turbine.name
        ))
    })?;
    if mode == ControlMode::VariableSpeed && !d.generator_dof {
        return Err(AeroError::Turbine(format!(
            "turbine `{}` has its generator degree of freedom off (ElastoDyn GenDOF = False: the \
             rotor speed is fixed), which control mode VariableSpeed contradicts",
            turbine.name
        )));
    }
    Ok(d)
}

/// The controlled march. Each step: the rotor is solved at the step's azimuth, speed and pitch;
/// the controller is called with the measured (unfiltered) generator speed and the rotor-average
/// wind and returns the generator torque and the pitch command; the drivetrain is advanced with
/// the aerodynamic and generator torques held over the step. Rigid shaft: the explicit Euler step
/// of `J dOmega/dt = T_aero - i T_gen eta^-s` (the aerodynamic torque is itself held over the
/// step, so a higher-order update would not add accuracy) and the azimuth by the trapezoid rule
/// `psi += dt (Omega_k + Omega_k+1) / 2` (both exact for the held torques); two-mass drivetrain:
/// its exact propagator ([`crate::drivetrain`]). The pitch command is applied from the next step
/// (an ideal actuator behind the controller's rate and angle limits).
#[allow(clippy::too_many_lines)] // to be split; listed in docs/architecture.md
fn simulate_controlled(
    turbine: &Turbine,
    inflow: &dyn Inflow,
    run: &AeroRunConfig,
    progress: &Progress,
) -> Result<AeroTimeSeries, AeroError> {
    let cc = &run.control;
    let d = controlled_drivetrain(turbine, cc.mode)?;
    let mut rosco = rosco_params(cc, &d)?;
    let n_steps = (run.duration_s / run.dt_s).round() as usize + 1;
    let dt = run.dt_s;
    let mut omega = Turbine::omega_rad_s(
        cc.initial_rotor_speed_rpm
            .unwrap_or(turbine.rotor_speed_rpm),
    );
    let mut pitch = cc
        .initial_pitch_deg
        .map_or(turbine.pitch_rad, f64::to_radians);
    let ratio = d.gearbox_ratio;
    let eta = d.gearbox_efficiency * d.generator_efficiency;
    let variable = cc.mode == ControlMode::VariableSpeed;
    let mut psi = run.initial_azimuth_deg.to_radians();
    let mut shaft = match d.torsional_stiffness_n_m_per_rad {
        None => Shaft::Rigid,
        Some(k) => Shaft::Flexible(Box::new(TwoMass::new(&d, k, variable, omega, psi, dt))),
    };
    progress.add_total(n_steps as u64);
    let rotor = RotorGeometry::new(turbine, run.yaw_misalignment_rad);
    let mut state = MarchState::new(turbine, inflow.hub_mean_speed_m_s(), dt);
    let mut ts = AeroTimeSeries::with_capacity(turbine.n_blades, n_steps, omega)?;
    for v in [
        &mut ts.generator_torque_n_m,
        &mut ts.electrical_power_w,
        &mut ts.generator_speed_rad_s,
        &mut ts.shaft_torque_n_m,
    ] {
        *v = windtrain_core::alloc::try_with_capacity(
            n_steps,
            "the rotor time series",
            &["duration_s", "dt_s"],
        )?;
    }
    let mut rec = run
        .record_elements
        .then(|| ElementRecord::new(turbine, n_steps));
    let mut ctl: Option<Controller> = None;
    // sign of the previous shaft torque of the rigid shaft (ElastoDyn's SgnPrvLSTQ)
    let mut sign = 1.0;
    for k in 0..n_steps {
        let t = run.start_time_s + k as f64 * dt;
        let loads = solve_rotor(
            turbine,
            &rotor,
            &mut state,
            inflow,
            t,
            psi,
            omega,
            pitch,
            run.dynamic_inflow,
            run.dynamic_inflow && k > 0,
            &mut ts,
        )?;
        let t_aero = dot(loads.moment_n_m, rotor.n_axis);
        let wind = loads.rotor_wind_m_s;
        if k == 0 {
            sign = if t_aero < 0.0 { -1.0 } else { 1.0 };
            if let Shaft::Flexible(s) = &mut shaft {
                s.preload(t_aero);
            }
        }
        // generator speed referred to the low-speed shaft, rad/s
        let omega_gen = match &shaft {
            Shaft::Rigid => omega,
            Shaft::Flexible(s) => s.generator_rad_s,
        };
        // generator torque holding the rotor in equilibrium at this step, N m (HSS); with the
        // generator held at its speed on a flexible shaft, the torque the shaft transmits
        let t_eq = match &shaft {
            Shaft::Flexible(s) if !variable && k > 0 => s.reaction_generator_torque_n_m(),
            _ => t_aero * d.gearbox_efficiency / ratio,
        };
        let (t_gen, pitch_next) = match ctl.as_mut() {
            None => {
                // first step: start the controller in steady state at the initial point
                ctl = Some(match rosco.take() {
                    Some(p) => Controller::Rosco(Box::new(RoscoController::new(
                        p,
                        omega * ratio,
                        pitch,
                        t_eq.max(0.0),
                        wind,
                    ))),
                    None => Controller::FixedSpeed(Box::new(FixedSpeedController::new(
                        &cc.fixed_speed,
                        turbine,
                        omega * 30.0 / PI,
                        d.rated_power_w,
                        eta,
                        pitch,
                        t_aero * omega * eta,
                    )?)),
                });
                (t_eq.max(0.0), pitch)
            }
            Some(Controller::Rosco(c)) => c.step(omega_gen * ratio, wind, dt),
            Some(Controller::FixedSpeed(c)) => {
                let p_el = match &shaft {
                    Shaft::Rigid => t_aero * omega * eta,
                    Shaft::Flexible(_) => t_eq * ratio * omega_gen * d.generator_efficiency,
                };
                (t_eq, c.step(p_el, dt))
            }
        };
        let hub_wind = inflow.velocity(0.0, turbine.hub_height_m, t);
        ts.push_step(&rotor, &loads, t, psi, omega, pitch, hub_wind)?;
        ts.generator_torque_n_m.push(t_gen);
        ts.electrical_power_w
            .push(t_gen * ratio * omega_gen * d.generator_efficiency);
        ts.generator_speed_rad_s.push(omega_gen * ratio);
        if let Some(r) = rec.as_mut() {
            r.store(k, &state.sols);
        }
        let step = StepTorques {
            t_s: t,
            t_aero,
            t_gen,
            dt,
        };
        let t_shaft = match &mut shaft {
            Shaft::Rigid if variable => step.rigid_variable(&d, &mut sign, &mut omega, &mut psi)?,
            Shaft::Rigid => {
                psi = run.initial_azimuth_deg.to_radians() + omega * ((k + 1) as f64 * dt);
                t_aero
            }
            Shaft::Flexible(s) => step.flexible(s, &mut omega, &mut psi)?,
        };
        ts.shaft_torque_n_m.push(t_shaft);
        pitch = pitch_next;
        progress.advance(1);
        // Every step: a step is at most a few ms (all blade elements of the largest deck), and
        // the check is one relaxed atomic load.
        progress.check()?;
    }
    ts.elements = rec;
    Ok(ts)
}

/// The torques held over one step of the controlled march.
struct StepTorques {
    /// Time of the step, s.
    t_s: f64,
    /// Aerodynamic torque, N m.
    t_aero: f64,
    /// Generator torque (HSS), N m.
    t_gen: f64,
    /// Step, s.
    dt: f64,
}

impl StepTorques {
    /// Advance the rigid rotor-speed DOF; returns the step's shaft torque `T_aero - J_r dOmega/dt`.
    fn rigid_variable(
        &self,
        d: &Drivetrain,
        sign: &mut f64,
        omega: &mut f64,
        psi: &mut f64,
    ) -> Result<f64, AeroError> {
        let f = if *sign > 0.0 {
            1.0 / d.gearbox_efficiency
        } else {
            d.gearbox_efficiency
        };
        let j = d.rotor_inertia_kg_m2 + d.gearbox_ratio.powi(2) * d.generator_inertia_kg_m2 * f;
        let net = self.t_aero - d.gearbox_ratio * self.t_gen * f;
        let next = *omega + self.dt * net / j;
        self.check(next, *omega)?;
        let t_shaft = self.t_aero - d.rotor_inertia_kg_m2 * net / j;
        if t_shaft != 0.0 {
            *sign = t_shaft.signum();
        }
        *psi += self.dt * 0.5 * (*omega + next);
        *omega = next;
        Ok(t_shaft)
    }

    /// Advance the two-mass drivetrain; returns the shaft torque at the step's start.
    fn flexible(&self, s: &mut TwoMass, omega: &mut f64, psi: &mut f64) -> Result<f64, AeroError> {
        let t_shaft = s.shaft_torque_n_m();
        let next = s.step(self.t_aero, self.t_gen);
        self.check(next, *omega)?;
        *omega = next;
        *psi = s.psi_rad;
        Ok(t_shaft)
    }

    /// The new rotor speed must be finite and positive.
    fn check(&self, next: f64, omega: f64) -> Result<(), AeroError> {
        if next.is_finite() && next > 0.0 {
            return Ok(());
        }
        Err(AeroError::Unstable(format!(
            "rotor speed {next} rad/s at t = {} s (from {omega} rad/s, aerodynamic torque {} N m, \
             generator torque {} N m); the rotor stopped or diverged: try a smaller dt_s or check \
             the controller file",
            self.t_s, self.t_aero, self.t_gen
        )))
    }
}
