//! The warnings of a computation as the Python user sees them: `WindtrainWarning`, about the
//! user's own values, once per process per message, at the user's line.
//!
//! Which messages a computation gives is the library's rule (the paper's own Table 2 stiffness
//! gives none, docs/model.md deviation 20); here they go to `windtrain._warnings.emit`, which
//! shows each message once per process and points the warning past the package's own frames.

use pyo3::prelude::*;

/// Warn `messages` that are about the user's values, each once per process (see the module doc).
pub fn warn_user<S: AsRef<str>>(py: Python<'_>, messages: &[S]) -> PyResult<()> {
    let keep: Vec<&str> = messages.iter().map(|m| m.as_ref()).collect();
    if keep.is_empty() {
        return Ok(());
    }
    py.import("windtrain._warnings")?
        .call_method1("emit", (keep,))?;
    Ok(())
}
