//! Mesh stiffness by ISO 6336-1 method B (paper eqs. 18-19).
//!
//! Single stiffness q' from the nine-coefficient fit in the virtual tooth numbers
//! z_n = z / (cos^2(beta_b) cos(beta)), c'_th = 1 / q', c' = c'_th C_M C_R C_B cos(beta) with
//! C_M = 0.8, C_R = 1 (solid blanks), C_B = (1 + 0.5 (1.2 - h_fP/m_n)) (1 - 0.02 (20 deg - alpha_n));
//! mesh stiffness c_gamma_alpha = c' (0.75 eps_alpha + 0.25) (eq. 19's G_T), c_gamma_beta =
//! 0.85 c_gamma_alpha. For internal gears 1/z_n2 = 0. Stiffnesses per unit face width are in
//! N/(mm um) as in the standard; [`IsoStiffness::mesh_n_per_m`] converts.

use serde::Serialize;

/// Coefficients C1..C9 of ISO 6336-1 eq. for q' in mm um / N.
const C: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];

/// One gear pair for the ISO calculation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoPair {
    /// Teeth of the pinion (external).
    pub z1: usize,
    /// Teeth of the wheel (ring teeth for an internal pair).
    pub z2: usize,
    /// Whether the wheel is an internal gear (ring).
    pub internal: bool,
    /// Normal module in m.
    pub normal_module_m: f64,
    /// Helix angle in rad.
    pub helix_angle_rad: f64,
    /// Normal pressure angle in rad.
    pub normal_pressure_angle_rad: f64,
    /// Profile shift coefficient of the pinion.
    pub x1: f64,
    /// Profile shift coefficient of the wheel.
    pub x2: f64,
    /// Basic rack addendum h_aP / m_n.
    pub addendum_coefficient: f64,
    /// Basic rack dedendum h_fP / m_n.
    pub dedendum_coefficient: f64,
}

/// ISO 6336-1 method B results.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IsoStiffness {
    /// Theoretical single stiffness c'_th in N/(mm um).
    pub c_th: f64,
    /// Single stiffness c' in N/(mm um).
    pub c_prime: f64,
    /// Transverse contact ratio eps_alpha.
    pub contact_ratio: f64,
    /// Mesh stiffness c_gamma_alpha in N/(mm um).
    pub c_gamma_alpha: f64,
    /// Mesh stiffness c_gamma_beta in N/(mm um).
    pub c_gamma_beta: f64,
}

impl IsoStiffness {
    /// Mesh stiffness c_gamma_alpha * face width in N/m (1 N/(mm um) = 1e9 N/m^2).
    pub fn mesh_n_per_m(&self, face_width_m: f64) -> f64 {
        self.c_gamma_alpha * 1e9 * face_width_m
    }
}

fn involute(a: f64) -> f64 {
    a.tan() - a
}

/// Inverse involute by Newton iteration (angles below 60 deg).
fn inv_involute(v: f64) -> f64 {
    let mut a = (3.0 * v).cbrt().clamp(1e-6, 1.0);
    for _ in 0..50 {
        let f = involute(a) - v;
        let df = a.tan().powi(2);
        if df <= 0.0 {
            break;
        }
        let step = f / df;
        a -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}

/// Transverse contact ratio eps_alpha with tip radii r + m_n (h_aP + x) (external) or
/// r - m_n (h_aP - x) (internal), at the working centre distance.
pub fn contact_ratio(p: &IsoPair) -> f64 {
    let beta = p.helix_angle_rad;
    let an = p.normal_pressure_angle_rad;
    let mt = p.normal_module_m / beta.cos();
    let at = (an.tan() / beta.cos()).atan();
    let (z1, z2) = (p.z1 as f64, p.z2 as f64);
    let (r1, r2) = (mt * z1 / 2.0, mt * z2 / 2.0);
    let (rb1, rb2) = (r1 * at.cos(), r2 * at.cos());
    let pbt = std::f64::consts::PI * mt * at.cos();
    let ha = p.addendum_coefficient * p.normal_module_m;
    if p.internal {
        let inv_w = involute(at) + 2.0 * an.tan() * (p.x2 - p.x1) / (z2 - z1);
        let awt = inv_involute(inv_w);
        let aw = (r2 - r1) * at.cos() / awt.cos();
        let ra1 = r1 + ha + p.x1 * p.normal_module_m;
        let ra2 = r2 - ha + p.x2 * p.normal_module_m;
        ((ra1 * ra1 - rb1 * rb1).sqrt() - (ra2 * ra2 - rb2 * rb2).sqrt() + aw * awt.sin()) / pbt
    } else {
        let inv_w = involute(at) + 2.0 * an.tan() * (p.x1 + p.x2) / (z1 + z2);
        let awt = inv_involute(inv_w);
        let aw = (r1 + r2) * at.cos() / awt.cos();
        let ra1 = r1 + ha + p.x1 * p.normal_module_m;
        let ra2 = r2 + ha + p.x2 * p.normal_module_m;
        ((ra1 * ra1 - rb1 * rb1).sqrt() + (ra2 * ra2 - rb2 * rb2).sqrt() - aw * awt.sin()) / pbt
    }
}

/// ISO 6336-1 method B stiffness of one pair.
pub fn iso6336_b(p: &IsoPair) -> IsoStiffness {
    let beta = p.helix_angle_rad;
    let an = p.normal_pressure_angle_rad;
    let bb = (beta.sin() * an.cos()).asin();
    let zn = |z: usize| z as f64 / (bb.cos().powi(2) * beta.cos());
    let inv_zn1 = 1.0 / zn(p.z1);
    let inv_zn2 = if p.internal { 0.0 } else { 1.0 / zn(p.z2) };
    let (x1, x2) = (p.x1, p.x2);
    let q = C[0]
        + C[1] * inv_zn1
        + C[2] * inv_zn2
        + C[3] * x1
        + C[4] * x1 * inv_zn1
        + C[5] * x2
        + C[6] * x2 * inv_zn2
        + C[7] * x1 * x1
        + C[8] * x2 * x2;
    let c_th = 1.0 / q;
    let c_b =
        (1.0 + 0.5 * (1.2 - p.dedendum_coefficient)) * (1.0 - 0.02 * (20.0 - an.to_degrees()));
    let c_prime = c_th * 0.8 * 1.0 * c_b * beta.cos();
    let eps = contact_ratio(p);
    let c_ga = c_prime * (0.75 * eps + 0.25);
    IsoStiffness {
        c_th,
        c_prime,
        contact_ratio: eps,
        c_gamma_alpha: c_ga,
        c_gamma_beta: 0.85 * c_ga,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tr_example(dedendum: f64) -> IsoPair {
        // ISO/TR 6336-30 example: m_n = 8 mm, z = 17/103, x = 0.145/0, beta = 15.8 deg.
        IsoPair {
            z1: 17,
            z2: 103,
            internal: false,
            normal_module_m: 0.008,
            helix_angle_rad: 15.8f64.to_radians(),
            normal_pressure_angle_rad: 20f64.to_radians(),
            x1: 0.145,
            x2: 0.0,
            addendum_coefficient: 1.0,
            dedendum_coefficient: dedendum,
        }
    }

    #[test]
    fn iso_tr_6336_30_example() {
        // Reference values of the worked example (c'_th 17.8558, c' 12.3705, c_gamma_alpha 17.4648,
        // c_gamma_beta 14.8451 N/(mm um)), with the example's basic rack profile D (h_fP = 1.4 m_n).
        let s = iso6336_b(&tr_example(1.4));
        // c'_th and c' depend only on the fit and factors: the example prints 4 decimals.
        assert!((s.c_th - 17.8558).abs() < 1e-3, "{}", s.c_th);
        assert!((s.c_prime - 12.3705).abs() < 1e-3, "{}", s.c_prime);
        // c_gamma also depends on eps_alpha, which the example computes from its actual tip
        // diameters (tip shortening, chamfers); from the nominal tip radii used here it differs
        // by about 2e-4 relative, so the tolerance is 1e-3 relative.
        assert!(
            (s.c_gamma_alpha / 17.4648 - 1.0).abs() < 1e-3,
            "{}",
            s.c_gamma_alpha
        );
        assert!(
            (s.c_gamma_beta / 14.8451 - 1.0).abs() < 1e-3,
            "{}",
            s.c_gamma_beta
        );
        // The trap: with the common h_fP = 1.25 m_n the result is about 8 % high.
        let wrong = iso6336_b(&tr_example(1.25));
        assert!(wrong.c_prime / s.c_prime > 1.07);
    }

    #[test]
    fn contact_ratio_standard_external() {
        // Spur, x = 0, 20 deg, z = 20/20: eps_alpha = 1.557 (textbook value).
        let p = IsoPair {
            z1: 20,
            z2: 20,
            internal: false,
            normal_module_m: 0.005,
            helix_angle_rad: 0.0,
            normal_pressure_angle_rad: 20f64.to_radians(),
            x1: 0.0,
            x2: 0.0,
            addendum_coefficient: 1.0,
            dedendum_coefficient: 1.25,
        };
        assert!((contact_ratio(&p) - 1.557).abs() < 2e-3);
    }
}
