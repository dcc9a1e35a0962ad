//! Static solution K q = F (paper eq. 17 without inertia and damping).
//!
//! The paper's boundary condition (carrier torque in, balancing torque T/i on the sun) leaves the
//! rigid-body rotation r free (K r = 0, r.F = 0). It is removed by solving
//! (K + a (M r)(M r)^T) q = F, whose solution is the particular one with r^T M q = 0.
//! Static mesh forces k (v.q - e) and the static load-sharing coefficients follow.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::GearError;
use crate::loadsharing::{GlobalLoadSharing, sl_sample};
use crate::model::GearModel;

/// Static equilibrium under a constant carrier torque.
#[derive(Debug, Clone, Serialize)]
pub struct StaticSolution {
    /// Carrier input torque in N m.
    pub carrier_torque_n_m: f64,
    /// Displacement of every DOF (m or rad), with the rigid-body rotation removed.
    pub displacement: Vec<f64>,
    /// Static normal mesh force of each half mesh in N (mesh-index order, see `Layout`).
    pub mesh_force_n: Vec<f64>,
    /// Static load-sharing coefficient of each half mesh.
    pub sl: Vec<f64>,
    /// Maximum sl per mesh type and side.
    pub global: GlobalLoadSharing,
}

impl GearModel {
    /// Solve K q = F + sum_j k_j e_j v_j for the given constant transmission-error values `te`
    /// (one per half mesh, in m) and carrier torque.
    pub(crate) fn solve_static(
        &self,
        carrier_torque_n_m: f64,
        te: &[f64],
    ) -> Result<Vec<f64>, GearError> {
        let n = self.dofs();
        let mut f = vec![0.0; n];
        self.load_vector(carrier_torque_n_m, &mut f);
        for s in &self.springs {
            if s.offset != 0.0 {
                for j in 0..s.len {
                    f[s.idx[j]] += s.k * s.offset * s.coef[j];
                }
            }
        }
        for (m, &e) in self.meshes.iter().zip(te) {
            let s = &m.spring;
            for j in 0..s.len {
                f[s.idx[j]] += s.k * e * s.coef[j];
            }
        }
        let mut k = self.stiffness_matrix();
        let mr: Vec<f64> = self
            .rigid_mode
            .iter()
            .zip(&self.mass)
            .map(|(r, m)| r * m)
            .collect();
        let mr2: f64 = mr.iter().map(|x| x * x).sum();
        let scale = k.diagonal().max() / mr2;
        for a in 0..n {
            for b in 0..n {
                k[(a, b)] += scale * mr[a] * mr[b];
            }
        }
        let chol = nalgebra::Cholesky::new(k).ok_or_else(|| {
            GearError::Numerical(
                "stiffness matrix is not positive definite after removing the rigid-body mode"
                    .into(),
            )
        })?;
        let q = chol.solve(&DVector::from_vec(f));
        if q.iter().any(|x| !x.is_finite()) {
            return Err(GearError::Numerical("static solution is not finite".into()));
        }
        Ok(q.as_slice().to_vec())
    }

    /// Static solution under a constant carrier torque (N m), transmission errors at zero.
    pub fn static_solution(&self, carrier_torque_n_m: f64) -> Result<StaticSolution, GearError> {
        if !carrier_torque_n_m.is_finite() {
            return Err(GearError::Torque(format!(
                "carrier torque {carrier_torque_n_m} N m is not finite"
            )));
        }
        let te = vec![0.0; self.layout.meshes()];
        let q = self.solve_static(carrier_torque_n_m, &te)?;
        let force: Vec<f64> = self
            .meshes
            .iter()
            .map(|m| m.spring.k * m.spring.project(&q))
            .collect();
        let mut sl = vec![0.0; force.len()];
        let loaded = sl_sample(&self.layout, &force, &mut sl);
        let mut acc = crate::loadsharing::Accumulator::new();
        acc.add(&self.layout, &sl, loaded);
        let (global, _) = acc.finish();
        Ok(StaticSolution {
            carrier_torque_n_m,
            displacement: q,
            mesh_force_n: force,
            sl,
            global,
        })
    }
}

/// Dense solve helper for tests and the LTI reference: (A) x = b by LU.
pub fn dense_solve(a: DMatrix<f64>, b: &[f64]) -> Option<Vec<f64>> {
    a.lu()
        .solve(&DVector::from_column_slice(b))
        .map(|x| x.as_slice().to_vec())
}
