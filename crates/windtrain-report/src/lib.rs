//! Report output without physics: SVG figures and the self-contained HTML page.
//!
//! The paper report and the campaign report both draw with it; it knows no gearbox, no wind and
//! no scenario, only strings and numbers with their units.
//!
//! - [`svg`]: line plots and heat maps as inline SVG, axes labelled with units;
//! - [`html`]: the page: sections of figures, tables and verdicts (what the paper reports, the
//!   trend it claims and whether this model reproduces it).

pub mod html;
pub mod svg;

pub use html::{Agreement, Section, Table, Verdict, render, write_report};
pub use svg::{HeatMap, LinePlot, Series, esc, heat_map, line_plot};
