//! The calibrated scenario as TOML with a header that says what was fitted, to what, and how well.

use std::path::Path;

use super::Calibration;
use crate::error::StudyError;

/// The calibrated scenario as TOML, opened by a comment block with the targets, the conditions,
/// the fitted values, the residuals and the uniqueness verdict.
pub fn calibrated_toml(c: &Calibration, title: &str) -> Result<String, StudyError> {
    let mut h = String::new();
    let line = |h: &mut String, s: &str| {
        for l in s.lines() {
            h.push_str("# ");
            h.push_str(l);
            h.push('\n');
        }
    };
    line(&mut h, title);
    line(
        &mut h,
        &format!(
            "Written by windtrain {} calibrate.",
            env!("CARGO_PKG_VERSION")
        ),
    );
    line(
        &mut h,
        "Targets (achieved by a fresh run of this file under the conditions):",
    );
    for t in &c.targets {
        line(
            &mut h,
            &format!(
                "  {:<9} target {:.5}  achieved {:.5}  residual {:+.2e}",
                t.quantity, t.target, t.achieved, t.residual
            ),
        );
    }
    line(
        &mut h,
        "Conditions of the target runs (not set in this file):",
    );
    for c in &c.conditions {
        line(&mut h, &format!("  {c}"));
    }
    if c.conditions.is_empty() {
        line(&mut h, "  (none)");
    }
    line(&mut h, "Fitted parameters:");
    for p in &c.parameters {
        line(
            &mut h,
            &format!(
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
            ),
        );
    }
    line(&mut h, &format!("Fit: {}", c.verdict));
    line(&mut h, &format!("Uniqueness: {}", c.uniqueness));
    line(
        &mut h,
        "Sensitivity d target / d parameter (per field unit):",
    );
    for (t, row) in c.targets.iter().zip(&c.sensitivity) {
        line(
            &mut h,
            &format!(
                "  {:<9} {}",
                t.quantity,
                row.iter()
                    .map(|v| format!("{v:+.4e}"))
                    .collect::<Vec<_>>()
                    .join("  ")
            ),
        );
    }
    let body = windtrain_core::to_string(&c.scenario, windtrain_core::ConfigFormat::Toml)?;
    Ok(format!("{h}\n{body}"))
}

/// Write the calibrated scenario (TOML with the header of [`calibrated_toml`]) whole, through
/// `windtrain_core::fsio`.
pub fn write_calibrated(c: &Calibration, path: &Path, title: &str) -> Result<(), StudyError> {
    let text = calibrated_toml(c, title)?;
    windtrain_core::fsio::write_atomic(path, text.as_bytes()).map_err(|e| StudyError::io(path, e))
}
