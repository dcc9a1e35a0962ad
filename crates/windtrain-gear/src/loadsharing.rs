//! Load-sharing coefficients (paper eqs. 39-40).
//!
//! sl_i(t) = N F_i(t) / sum_j F_j(t) for each side (L/R) and mesh type (sun-planet, ring-planet),
//! F the dynamic mesh force of the half mesh. The global SL is the maximum of sl_i over planets and
//! over the evaluated window; the amplitude (Table 3) is max - min over the same set. Samples where
//! sum_j F_j <= 0 (an unloaded set) have no defined sl: they are set to NaN, excluded and counted.

use serde::Serialize;

use crate::model::{Layout, MeshKind, Side};

/// Global load-sharing values per mesh type and side (eq. 40).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GlobalLoadSharing {
    /// Sun-planet, left half.
    pub sp_left: f64,
    /// Sun-planet, right half.
    pub sp_right: f64,
    /// Ring-planet, left half.
    pub rp_left: f64,
    /// Ring-planet, right half.
    pub rp_right: f64,
}

impl GlobalLoadSharing {
    pub(crate) fn get_mut(&mut self, mesh: MeshKind, side: Side) -> &mut f64 {
        match (mesh, side) {
            (MeshKind::SunPlanet, Side::Left) => &mut self.sp_left,
            (MeshKind::SunPlanet, Side::Right) => &mut self.sp_right,
            (MeshKind::RingPlanet, Side::Left) => &mut self.rp_left,
            (MeshKind::RingPlanet, Side::Right) => &mut self.rp_right,
        }
    }
    /// Value for one mesh type and side.
    pub fn get(&self, mesh: MeshKind, side: Side) -> f64 {
        let mut c = *self;
        *c.get_mut(mesh, side)
    }
    fn filled(v: f64) -> Self {
        GlobalLoadSharing {
            sp_left: v,
            sp_right: v,
            rp_left: v,
            rp_right: v,
        }
    }
}

/// sl_i for all half meshes from one sample of mesh forces (mesh-index order), into `out`.
/// Returns false if some set was unloaded (its entries are NaN).
pub fn sl_sample(layout: &Layout, force: &[f64], out: &mut [f64]) -> bool {
    let n = layout.planets;
    let mut ok = true;
    for m in MeshKind::BOTH {
        for s in Side::BOTH {
            let i0 = layout.mesh_index(m, s, 0);
            let sum: f64 = force[i0..i0 + n].iter().sum();
            for p in 0..n {
                out[i0 + p] = if sum > 0.0 {
                    n as f64 * force[i0 + p] / sum
                } else {
                    ok = false;
                    f64::NAN
                };
            }
        }
    }
    ok
}

/// Running max/min of sl over a window.
#[derive(Debug, Clone)]
pub(crate) struct Accumulator {
    pub max: GlobalLoadSharing,
    pub min: GlobalLoadSharing,
    pub samples: usize,
    pub unloaded: usize,
}

impl Accumulator {
    pub fn new() -> Self {
        Accumulator {
            max: GlobalLoadSharing::filled(f64::NEG_INFINITY),
            min: GlobalLoadSharing::filled(f64::INFINITY),
            samples: 0,
            unloaded: 0,
        }
    }
    pub fn add(&mut self, layout: &Layout, sl: &[f64], loaded: bool) {
        self.samples += 1;
        if !loaded {
            self.unloaded += 1;
            return;
        }
        for m in MeshKind::BOTH {
            for s in Side::BOTH {
                for p in 0..layout.planets {
                    let v = sl[layout.mesh_index(m, s, p)];
                    let mx = self.max.get_mut(m, s);
                    *mx = mx.max(v);
                    let mn = self.min.get_mut(m, s);
                    *mn = mn.min(v);
                }
            }
        }
    }
    /// (global SL, amplitude); NaN where no loaded sample was seen.
    pub fn finish(&self) -> (GlobalLoadSharing, GlobalLoadSharing) {
        let mut g = self.max;
        let mut a = self.max;
        for m in MeshKind::BOTH {
            for s in Side::BOTH {
                let mx = self.max.get(m, s);
                let mn = self.min.get(m, s);
                if mx.is_finite() {
                    *a.get_mut(m, s) = mx - mn;
                } else {
                    *g.get_mut(m, s) = f64::NAN;
                    *a.get_mut(m, s) = f64::NAN;
                }
            }
        }
        (g, a)
    }
}
