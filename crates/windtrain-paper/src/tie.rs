//! What the in-plane herringbone tie does to a scenario's load sharing (review gear.md M1).
//!
//! In this model, as in the paper's, the two helical halves of each member translate in-plane
//! independently unless `gearbox.herringbone_tie_n_per_m` ties them. [`herringbone_tie`] runs the
//! scenario under Table 3's first-row conditions (wind shear only, exponent 0, the paper case
//! length: the conditions the calibrated scenario was fitted to) with the tie off and at the
//! stiffnesses of [`TIE_STIFFNESSES_N_PER_M`], and keeps the per-half SL beside the whole-planet
//! SL and K_gamma. The hub torque does not depend on the gearbox, so the rotor runs once; each
//! gear case runs on the exact integrator where it is valid (the linear constant-stiffness model),
//! else on the scenario's own.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use windtrain_core::Progress;
use windtrain_gear::GearIntegrator;
use windtrain_gear::discrete::exact_unsupported;

use crate::sharing::{WholePlanet, tensile_output_samples};
use windtrain_study::calibrate::{paper_table3_conditions, with_conditions};
use windtrain_study::error::StudyError;
use windtrain_study::loadsharing::PerMeshSide;
use windtrain_study::pipeline::{aero_stage, gear_stage};
use windtrain_study::scenario::Scenario;

/// The tie stiffnesses of the report's table, N/m (0: independent halves, the paper's model).
pub const TIE_STIFFNESSES_N_PER_M: [f64; 4] = [0.0, 1e9, 1e10, 1e11];

/// One tie stiffness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TieRow {
    /// In-plane tie between the helical halves, N/m (0: none).
    pub tie_n_per_m: f64,
    /// Per-half global SL, eqs. 39-40 (None if the case failed).
    pub sl: Option<PerMeshSide<f64>>,
    /// Whole-planet SL, K_gamma and helix split (None if the case failed).
    pub whole: Option<WholePlanet>,
    /// Output samples of the window with a pulling mesh (None if the case failed).
    pub tensile_output_samples: Option<usize>,
    /// The failure, if any.
    pub error: Option<String>,
}

/// The tie table of one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HerringboneTie {
    /// The conditions every row ran under (Table 3's first row), `path=value`.
    pub conditions: Vec<String>,
    /// The gear integrator used (`exact` or `rk4`).
    pub integrator: String,
    /// Planets of the gearbox.
    pub planet_count: usize,
    /// One row per tie stiffness, in the order given.
    pub rows: Vec<TieRow>,
}

/// Run `base` under Table 3's first-row conditions at each tie stiffness of `ties_n_per_m`.
pub fn herringbone_tie(
    base: &Scenario,
    ties_n_per_m: &[f64],
    progress: &Progress,
) -> Result<HerringboneTie, StudyError> {
    let conditions = paper_table3_conditions(base);
    let mut case = with_conditions(base, &conditions)?;
    let model = windtrain_gear::GearModel::new(&case.gearbox)?;
    if exact_unsupported(&model).is_none() {
        case.gear_solver.integrator = GearIntegrator::Exact;
    }
    let integrator = match case.gear_solver.integrator {
        GearIntegrator::Exact => "exact",
        GearIntegrator::Rk4 => "rk4",
        GearIntegrator::Auto => "auto",
    };
    progress.check()?;
    let (aero, _) = aero_stage(&case, &Progress::new())?;
    progress.add_total(ties_n_per_m.len() as u64);
    let rows = ties_n_per_m
        .par_iter()
        .map(|&k| {
            progress.check()?;
            let mut sc = case.clone();
            sc.gearbox.herringbone_tie_n_per_m = (k > 0.0).then_some(k);
            windtrain_core::Validate::validate(&sc)?;
            let row = match gear_stage(&sc, &aero, &Progress::new()) {
                Ok(g) => TieRow {
                    tie_n_per_m: k,
                    sl: Some(g.load_sharing.map(|w| w.global_sl)),
                    whole: Some(WholePlanet::of(&g.planet_sharing)),
                    tensile_output_samples: Some(tensile_output_samples(
                        &g,
                        sc.simulation.transient_s,
                    )),
                    error: None,
                },
                Err(e) if matches!(e, StudyError::Config(_)) || e.ends_a_sweep() => {
                    return Err(e);
                }
                Err(e) => TieRow {
                    tie_n_per_m: k,
                    sl: None,
                    whole: None,
                    tensile_output_samples: None,
                    error: Some(e.to_string()),
                },
            };
            progress.advance(1);
            Ok(row)
        })
        .collect::<Result<Vec<_>, StudyError>>()?;
    Ok(HerringboneTie {
        conditions,
        integrator: integrator.into(),
        planet_count: case.gearbox.planet_count,
        rows,
    })
}
