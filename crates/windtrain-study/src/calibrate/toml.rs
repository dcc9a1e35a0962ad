//! The calibrated scenario as TOML with a header that says what was fitted, to what, and how well.

use std::path::Path;

use super::Calibration;
use crate::error::StudyError;

/// The title of the calibrated scenario `windtrain calibrate --out` writes.
pub const CALIBRATE_TITLE: &str = "Calibrated scenario (windtrain calibrate)";

/// The calibrated scenario as TOML, opened by a comment block with the title, the targets, the
/// conditions, the fitted values, the residuals and the uniqueness verdict
/// (`calibration_lines`).
pub fn calibrated_toml(c: &Calibration, title: &str) -> Result<String, StudyError> {
    let mut h = String::new();
    let written = format!(
        "Written by windtrain {} calibrate.",
        env!("CARGO_PKG_VERSION")
    );
    for l in [title.to_string(), written]
        .iter()
        .chain(&calibration_lines(c))
        .flat_map(|s| s.lines())
    {
        h.push_str("# ");
        h.push_str(l);
        h.push('\n');
    }
    let body = windtrain_core::to_string(&c.scenario, windtrain_core::ConfigFormat::Toml)?;
    Ok(format!("{h}\n{body}"))
}

/// What a calibration found, as text: the header of [`calibrated_toml`] without its title, and
/// its cost (iterations, starts, evaluations, gear simulations, wall time). The one rendering
/// every front end prints.
pub fn calibration_text(c: &Calibration) -> String {
    let mut lines = calibration_lines(c);
    lines.push(format!(
        "Cost: {} iterations, {} starts, {} evaluations, {} gear simulations, {:.1} s",
        c.iterations, c.starts, c.evaluations, c.simulations, c.elapsed_s
    ));
    lines.join("\n")
}

/// The lines that describe a calibration: targets with what a fresh run achieved, conditions,
/// fitted parameters (on a bound, by superposition), the fit verdict, uniqueness, sensitivity.
fn calibration_lines(c: &Calibration) -> Vec<String> {
    let mut h = vec!["Targets (achieved by a fresh run of this file under the conditions):".into()];
    for t in &c.targets {
        h.push(format!(
            "  {:<9} target {:.5}  achieved {:.5}  residual {:+.2e}",
            t.quantity, t.target, t.achieved, t.residual
        ));
    }
    h.push("Conditions of the target runs (not set in this file):".into());
    for c in &c.conditions {
        h.push(format!("  {c}"));
    }
    if c.conditions.is_empty() {
        h.push("  (none)".into());
    }
    h.push("Fitted parameters:".into());
    for p in &c.parameters {
        h.push(format!(
            "  {} = {:.6e}  (bounds {:e} .. {:e}{}{})",
            p.path,
            p.value,
            p.lower,
            p.upper,
            if p.at_bound { ", ON A BOUND" } else { "" },
            if p.superposed {
                ", by superposition"
            } else {
                ""
            }
        ));
    }
    h.push(format!("Fit: {}", c.verdict));
    h.push(format!("Uniqueness: {}", c.uniqueness));
    h.push("Sensitivity d target / d parameter (per field unit):".into());
    for (t, row) in c.targets.iter().zip(&c.sensitivity) {
        let row: Vec<String> = row.iter().map(|v| format!("{v:+.4e}")).collect();
        h.push(format!("  {:<9} {}", t.quantity, row.join("  ")));
    }
    h
}

/// Write the calibrated scenario (TOML with the header of [`calibrated_toml`]) whole, through
/// `windtrain_core::fsio`.
pub fn write_calibrated(c: &Calibration, path: &Path, title: &str) -> Result<(), StudyError> {
    let text = calibrated_toml(c, title)?;
    windtrain_core::fsio::write_atomic(path, text.as_bytes()).map_err(|e| StudyError::io(path, e))
}
