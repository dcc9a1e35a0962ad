//! The warnings of a computation as the Python user sees them: `WindtrainWarning`, about the
//! user's own values, once per process per message, at the user's line.
//!
//! The paper's documented defaults are not the user's values: the mesh stiffness of Table 2 is
//! 7.7-8.3 times the ISO 6336-1 method B value for the default face width (docs/model.md,
//! deviation 20), so the warnings a default gearbox gives are dropped here (the CLI still prints
//! them). The rest go to `windtrain._warnings.emit`, which shows each message once per process and
//! points the warning past the package's own frames.

use pyo3::prelude::*;
use std::sync::OnceLock;

/// The warnings the paper's default gearbox gives, bare and with the scenario's `gearbox: `
/// prefix (a constant of the build, computed once).
fn paper_default_warnings() -> &'static [String] {
    static DEFAULTS: OnceLock<Vec<String>> = OnceLock::new();
    DEFAULTS.get_or_init(|| {
        let cfg = windtrain::gear::GearboxConfig::default();
        let bare = windtrain::gear::GearModel::new(&cfg)
            .map(|m| m.warnings)
            .unwrap_or_default();
        let prefixed = bare.iter().map(|m| format!("gearbox: {m}"));
        bare.iter().cloned().chain(prefixed).collect()
    })
}

/// Warn `messages` that are about the user's values, each once per process (see the module doc).
pub fn warn_user<S: AsRef<str>>(py: Python<'_>, messages: &[S]) -> PyResult<()> {
    let defaults = paper_default_warnings();
    let keep: Vec<&str> = messages
        .iter()
        .map(|m| m.as_ref())
        .filter(|m| !defaults.iter().any(|d| d == m))
        .collect();
    if keep.is_empty() {
        return Ok(());
    }
    py.import("windtrain._warnings")?
        .call_method1("emit", (keep,))?;
    Ok(())
}
