//! Large output buffers that fail as errors: a run's buffers are reserved up front with
//! `try_reserve_exact`, so a memory limit (`ulimit -v`, a container's) that refuses them ends the
//! run with a message naming what was being allocated and the fields that size it, instead of
//! Rust's allocation abort (exit 134).

use crate::ConfigError;

/// An empty vector with room for `n` values, or an error naming `what` (e.g. `the rotor time
/// series`), its size in MiB and the configuration `fields` that set `n`.
pub fn try_with_capacity<T>(n: usize, what: &str, fields: &[&str]) -> Result<Vec<T>, ConfigError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        let mib = n as f64 * std::mem::size_of::<T>() as f64 / 1048576.0;
        ConfigError::inconsistent(
            fields,
            format!(
                "the allocator refused {mib:.0} MiB for {what} (memory or address-space limit); \
                 shorten the run or sample it less often"
            ),
        )
    })?;
    Ok(v)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_refused_buffer_is_an_error_naming_it() {
        let v: Vec<f64> = super::try_with_capacity(16, "x", &["duration_s"]).unwrap();
        assert!(v.capacity() >= 16 && v.is_empty());
        // More than the address space: refused by the allocator (capacity overflow), not abort.
        let e = super::try_with_capacity::<[f64; 1024]>(
            usize::MAX / 4096,
            "the gear series",
            &["duration_s", "output_rate_hz"],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("the gear series") && e.contains("duration_s, output_rate_hz"),
            "{e}"
        );
    }
}
