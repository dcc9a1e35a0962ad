//! The report's sections, one file per figure group or table of the paper.

mod beyond;
mod contribution;
mod dynamics;
mod grids;
mod revolution;
mod tables;
mod tie;

pub(crate) use beyond::beyond_section;
pub(crate) use contribution::contribution_section;
pub(crate) use dynamics::dynamics_section;
pub(crate) use grids::{Support, grid_section, section_311_verdict};
pub(crate) use revolution::revolution_section;
pub(crate) use tables::{one_factor_section, paper_difference_pct};
pub(crate) use tie::{reading as tie_reading, tie_section};

pub(crate) fn fmt4(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.4}"))
        .unwrap_or_else(|| "failed".into())
}
