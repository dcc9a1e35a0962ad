//! The data of the paper's one-factor tables (Tables 3 and 4) and the wind-effect switches they
//! set: below calibration (which fits to Table 3's first row) and the paper crate (which runs and
//! reports both tables), so the runs never import the report.

use serde::{Deserialize, Serialize};

use crate::scenario::{PaperConfig, Scenario};

/// Which of the paper's three wind effects are on (the scenario's `wind.turbulence`,
/// `wind.tower_shadow` and `wind.wind_shear` switches).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Effects {
    /// Turbulence (eqs. 26-28).
    pub turbulence: bool,
    /// Tower shadow (eqs. 34-36).
    pub tower_shadow: bool,
    /// Wind shear (eqs. 30-31).
    pub wind_shear: bool,
}

/// No effect ([`Effects::NONE`]): what a table that leaves a switch out means for it.
impl Default for Effects {
    fn default() -> Self {
        Effects::NONE
    }
}

impl windtrain_core::Validate for Effects {
    /// Any combination of the three switches is a valid case.
    fn validate(&self) -> Result<(), windtrain_core::ConfigError> {
        Ok(())
    }
}

impl Effects {
    /// All three effects: the paper's "turbulent" run.
    pub const ALL: Effects = Effects {
        turbulence: true,
        tower_shadow: true,
        wind_shear: true,
    };
    /// No effect: steady uniform inflow.
    pub const NONE: Effects = Effects {
        turbulence: false,
        tower_shadow: false,
        wind_shear: false,
    };
    /// Wind shear alone (Table 3, Fig. 9).
    pub const SHEAR: Effects = Effects {
        wind_shear: true,
        ..Effects::NONE
    };
    /// Wind shear and tower shadow, no turbulence (Table 4, Figs. 10 and 12-15).
    pub const SHEAR_SHADOW: Effects = Effects {
        tower_shadow: true,
        ..Effects::SHEAR
    };

    /// The switches given as a table (`{turbulence = true}`, a Python dict): read as a
    /// configuration is, onto [`Effects::NONE`] (a key left out is off), unknown keys and
    /// non-booleans refused with the key named (`effects.shear`).
    pub fn from_value(v: serde_json::Value) -> Result<Effects, windtrain_core::ConfigError> {
        windtrain_core::load_value::<Effects>(v, &[]).map_err(|e| e.prefixed("effects"))
    }

    /// `base` with these effect switches set.
    pub fn apply(self, base: &Scenario) -> Scenario {
        let mut s = base.clone();
        s.wind.turbulence = self.turbulence;
        s.wind.wind_shear = self.wind_shear;
        s.wind.tower_shadow = self.tower_shadow;
        s
    }

    /// A short description, e.g. `shear + tower shadow` (`no effects` when all are off).
    pub fn label(self) -> String {
        let names: Vec<&str> = [
            (self.turbulence, "turbulence"),
            (self.wind_shear, "shear"),
            (self.tower_shadow, "tower shadow"),
        ]
        .iter()
        .filter(|(on, _)| *on)
        .map(|(_, n)| *n)
        .collect();
        if names.is_empty() {
            "no effects".into()
        } else {
            names.join(" + ")
        }
    }
}

/// The old positional form `(turbulence, shear, shadow)`, kept so that callers of
/// `windtrain_paper::analyses::one_factor_table` with a tuple still compile; prefer the named fields.
impl From<(bool, bool, bool)> for Effects {
    fn from((turbulence, wind_shear, tower_shadow): (bool, bool, bool)) -> Self {
        Effects {
            turbulence,
            tower_shadow,
            wind_shear,
        }
    }
}

/// One of the paper's one-factor tables: the parameter swept, the effects on, and what the paper
/// printed. The one home of these defaults: `windtrain paper`, the Python bindings and
/// `windtrain.paper.one_factor_table` all read [`TABLE3`] and [`TABLE4`].
#[derive(Debug, Clone, Copy)]
pub struct PaperTable {
    /// The table's number in the paper.
    pub number: u32,
    /// Scenario path of the parameter swept.
    pub parameter: &'static str,
    /// What the parameter is, in words (`shear exponent`).
    pub name: &'static str,
    /// Unit of the parameter (`-` when dimensionless).
    pub unit: &'static str,
    /// The effects on in every row.
    pub effects: Effects,
    /// How the results and the report describe those effects.
    pub label: &'static str,
    /// The sub-directory of `windtrain paper --out` the cases are written to.
    pub dir: &'static str,
    /// The paper's rows: (value, SL_rp^L, SL_sp^L).
    pub paper_rows: &'static [(f64, f64, f64)],
    /// The values swept by default, from the scenario's `study.paper`.
    values: fn(&PaperConfig) -> &[f64],
}

impl PaperTable {
    /// The values swept by default: `study.paper.shear_exponents` (Table 3) or
    /// `study.paper.tower_top_radii_m` (Table 4).
    pub fn default_values<'a>(&self, p: &'a PaperConfig) -> &'a [f64] {
        (self.values)(p)
    }

    /// The paper's table that sweeps `parameter` (a scenario path), if any.
    pub fn for_parameter(parameter: &str) -> Option<&'static PaperTable> {
        [&TABLE3, &TABLE4]
            .into_iter()
            .find(|t| t.parameter == parameter)
    }
}

fn shear_exponents(p: &PaperConfig) -> &[f64] {
    &p.shear_exponents
}

fn tower_top_radii_m(p: &PaperConfig) -> &[f64] {
    &p.tower_top_radii_m
}

/// Table 3: SL against the wind-shear exponent, shear only (the paper: "only the wind shear").
pub const TABLE3: PaperTable = PaperTable {
    number: 3,
    parameter: "wind.shear_exponent",
    name: "shear exponent",
    unit: "-",
    effects: Effects::SHEAR,
    label: "wind shear only (no tower shadow, no turbulence), as the paper's Table 3",
    dir: "table3",
    paper_rows: &[
        (0.0, 1.2127, 1.0360),
        (0.1, 1.2133, 1.0361),
        (0.14, 1.2116, 1.0362),
        (0.17, 1.2138, 1.0363),
        (0.22, 1.2141, 1.0364),
        (0.32, 1.2143, 1.0365),
    ],
    values: shear_exponents,
};

/// Table 4: SL against the tower top radius, shear and shadow (the paper does not say which
/// effects are on; docs/model.md deviation 26).
pub const TABLE4: PaperTable = PaperTable {
    number: 4,
    parameter: "wind.tower_top_radius_m",
    name: "tower top radius",
    unit: "m",
    effects: Effects::SHEAR_SHADOW,
    label: "wind shear and tower shadow, no turbulence (the paper does not say; section 3.1.1's \
            setting)",
    dir: "table4",
    paper_rows: &[
        (0.6, 1.2181, 1.0378),
        (0.7, 1.2186, 1.0378),
        (0.8, 1.2234, 1.0392),
        (1.0, 1.2350, 1.0402),
    ],
    values: tower_top_radii_m,
};

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    /// Issue 24 item 4: the table form of the switches, read as a configuration (it was a
    /// key-by-key parser in the Python bindings).
    #[test]
    fn effects_from_a_table() {
        use super::Effects;
        let e = Effects::from_value(serde_json::json!({"turbulence": true})).unwrap();
        assert_eq!(
            e,
            Effects {
                turbulence: true,
                ..Effects::NONE
            }
        );
        let all = serde_json::json!({"turbulence": true, "tower_shadow": true, "wind_shear": true});
        assert_eq!(Effects::from_value(all).unwrap(), Effects::ALL);
        let e = Effects::from_value(serde_json::json!({"shear": true})).unwrap_err();
        assert_eq!(e.field(), Some("effects.shear"));
        assert!(e.to_string().contains("wind_shear"), "{e}");
        let e = Effects::from_value(serde_json::json!({"turbulence": "yes"})).unwrap_err();
        assert!(
            e.to_string().contains("turbulence") && e.to_string().contains("yes"),
            "{e}"
        );
    }
}
