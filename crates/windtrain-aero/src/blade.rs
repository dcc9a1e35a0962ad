//! Blade geometry: the blade elements (radius, chord, twist) and the polar each element uses.
//!
//! Elements lie strictly between the hub and the tip radius; the integration adds zero load at the
//! hub and at the tip (so the load at the tip is exactly zero, see `rotor.rs`).

use crate::{AeroError, Polar};

/// Blade elements and their airfoils.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Blade {
    /// Element radius measured along the blade from the rotor apex, m (strictly increasing).
    pub r_m: Vec<f64>,
    /// Chord, m (> 0).
    pub chord_m: Vec<f64>,
    /// Aerodynamic twist, rad (positive towards feather: alpha = phi - twist - pitch).
    pub twist_rad: Vec<f64>,
    /// Index into `polars` for each element.
    pub polar_index: Vec<usize>,
    /// The distinct polars the elements refer to.
    pub polars: Vec<Polar>,
}

impl Blade {
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.r_m.len()
    }

    /// Whether the blade has no elements.
    pub fn is_empty(&self) -> bool {
        self.r_m.is_empty()
    }

    /// The polar of element `i`.
    #[inline]
    pub fn polar(&self, i: usize) -> &Polar {
        &self.polars[self.polar_index[i]]
    }

    /// Check lengths, ordering, positivity, polar references, and that every element lies strictly
    /// inside (`hub_radius_m`, `tip_radius_m`).
    pub fn validate(&self, hub_radius_m: f64, tip_radius_m: f64) -> Result<(), AeroError> {
        let n = self.r_m.len();
        // The radii first: with the tip inside the hub every element would be reported as
        // misplaced, or the blade as empty, which hides the real mistake (review row TT04).
        if hub_radius_m.partial_cmp(&tip_radius_m) != Some(std::cmp::Ordering::Less) {
            return Err(AeroError::Blade(format!(
                "tip_radius_m = {tip_radius_m} m must exceed hub_radius_m = {hub_radius_m} m"
            )));
        }
        if n == 0 {
            return Err(AeroError::Blade("no blade elements".into()));
        }
        if self.chord_m.len() != n || self.twist_rad.len() != n || self.polar_index.len() != n {
            return Err(AeroError::Blade(format!(
                "table lengths differ: {n} radii, {} chords, {} twists, {} polar indices",
                self.chord_m.len(),
                self.twist_rad.len(),
                self.polar_index.len()
            )));
        }
        for i in 0..n {
            let r = self.r_m[i];
            if !(r.is_finite() && r > hub_radius_m && r < tip_radius_m) {
                return Err(AeroError::Blade(format!(
                    "element {i}: r = {r} m must lie strictly inside ({hub_radius_m}, {tip_radius_m}) m"
                )));
            }
            if i > 0 && r <= self.r_m[i - 1] {
                return Err(AeroError::Blade(format!(
                    "element {i}: radii must increase strictly ({r} m after {} m)",
                    self.r_m[i - 1]
                )));
            }
            // At most the tip radius: a chord of 1e308 m validated and gave NaN loads (found by
            // crates/windtrain-aero/tests/fuzz_files.rs).
            let c = self.chord_m[i];
            if !(c.is_finite() && c > 0.0 && c <= tip_radius_m) {
                return Err(AeroError::Blade(format!(
                    "element {i} (r = {r} m): chord = {c} m must be positive and at most the tip \
                     radius ({tip_radius_m} m)"
                )));
            }
            if !self.twist_rad[i].is_finite() {
                return Err(AeroError::Blade(format!(
                    "element {i} (r = {r} m): twist is not finite"
                )));
            }
            if self.polar_index[i] >= self.polars.len() {
                return Err(AeroError::Blade(format!(
                    "element {i} (r = {r} m): polar {} missing (only {} polars)",
                    self.polar_index[i],
                    self.polars.len()
                )));
            }
        }
        for p in &self.polars {
            p.validate()?;
        }
        Ok(())
    }

    /// Trapezoid weights, m, of the elements for an integral over (`hub`, `tip`) with zero
    /// integrand at both ends: `integral ~= sum_i w_i g(r_i)`.
    pub fn trapezoid_weights(&self, hub_radius_m: f64, tip_radius_m: f64) -> Vec<f64> {
        let n = self.r_m.len();
        (0..n)
            .map(|i| {
                let lo = if i == 0 {
                    hub_radius_m
                } else {
                    self.r_m[i - 1]
                };
                let hi = if i + 1 == n {
                    tip_radius_m
                } else {
                    self.r_m[i + 1]
                };
                0.5 * (hi - lo)
            })
            .collect()
    }
}
