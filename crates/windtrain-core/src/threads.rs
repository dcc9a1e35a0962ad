//! Running work on a rayon pool of a chosen size, never touching the global pool, and the one
//! bound on a requested thread count (`--threads` on the command line, `n_threads` in Python).

use crate::ConfigError;

/// Largest thread count a caller may ask for. Each thread is an OS thread; far more than the
/// machine's cores only costs start-up time (100 000 threads took minutes on an 8 x 8 field).
pub const MAX_THREADS: usize = 1024;

/// Check a requested thread count: `name` is the option or argument (e.g. `--threads`,
/// `n_threads`), `n` the value. Allowed: [1, [`MAX_THREADS`]].
pub fn check(name: &str, n: i64) -> Result<usize, ConfigError> {
    match usize::try_from(n) {
        Ok(k) if (1..=MAX_THREADS).contains(&k) => Ok(k),
        _ => Err(ConfigError::out_of_range(
            name,
            n,
            &format!("[1, {MAX_THREADS}]"),
        )),
    }
}

/// The environment variables that choose a thread count when none is given, in the order they
/// are read: rayon's own, then OpenMP's (Dask, Ray and batch schedulers set it).
pub const ENV_VARS: [&str; 2] = ["RAYON_NUM_THREADS", "OMP_NUM_THREADS"];

/// The thread count the environment asks for, checked like `--threads` ([`check`], the variable
/// named): the first of [`ENV_VARS`] that is set and not empty. OpenMP's list form (`4,2`, one
/// count per nesting level) counts by its first entry. `Ok(None)` when neither is set (every
/// core); a value that is not a whole number in [1, [`MAX_THREADS`]] is refused.
pub fn from_env() -> Result<Option<usize>, ConfigError> {
    from_vars(|name| std::env::var(name).ok())
}

/// [`from_env`] over any variable lookup (for tests, which must not set the process's).
pub fn from_vars(get: impl Fn(&str) -> Option<String>) -> Result<Option<usize>, ConfigError> {
    for name in ENV_VARS {
        let Some(text) = get(name) else { continue };
        let first = text.split(',').next().unwrap_or("").trim();
        if first.is_empty() {
            continue;
        }
        return match first.parse::<i64>() {
            Ok(n) => check(name, n).map(Some),
            Err(_) => Err(ConfigError::out_of_range(
                name,
                format!("{text:?}"),
                &format!("a whole number in [1, {MAX_THREADS}]"),
            )),
        };
    }
    Ok(None)
}

/// The thread count a front end runs with: the one asked for (`--threads`, `n_threads`), else the
/// environment's ([`from_env`]), both checked; `None`: every core.
pub fn resolve(requested: Option<usize>, name: &str) -> Result<Option<usize>, ConfigError> {
    match requested {
        Some(n) => check(name, i64::try_from(n).unwrap_or(i64::MAX)).map(Some),
        None => from_env(),
    }
}

/// Run `f` inside a rayon pool with `n_threads` threads (`None`: the environment's count if it
/// is valid, capped at [`MAX_THREADS`] (front ends refuse a bad one first, see [`resolve`]),
/// else every core; rayon never reads `RAYON_NUM_THREADS` itself here). Falls back to running
/// `f` on the current thread if a pool cannot be built.
pub fn with_threads<R, F>(n_threads: Option<usize>, f: F) -> R
where
    F: FnOnce() -> R + Send,
    R: Send,
{
    let n = n_threads
        .or_else(|| from_env().ok().flatten())
        .or_else(|| std::thread::available_parallelism().ok().map(|n| n.get()))
        .unwrap_or(1);
    let builder = rayon::ThreadPoolBuilder::new().num_threads(n.clamp(1, MAX_THREADS));
    match builder.build() {
        Ok(pool) => pool.install(f),
        Err(_) => f(),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn pool_size_is_honoured() {
        let n = super::with_threads(Some(2), rayon::current_num_threads);
        assert_eq!(n, 2);
    }

    #[test]
    fn thread_counts_are_bounded_and_named() {
        assert_eq!(super::check("--threads", 1).unwrap(), 1);
        assert_eq!(super::check("--threads", 1024).unwrap(), 1024);
        for bad in [0, -1, 1025, 100_000, i64::MAX] {
            let e = super::check("n_threads", bad).unwrap_err().to_string();
            assert!(e.contains("n_threads") && e.contains("[1, 1024]"), "{e}");
        }
    }

    /// Defect 10 of the reliability review: `RAYON_NUM_THREADS=100000` and
    /// `OMP_NUM_THREADS=50000` bypassed the cap (a run stalled starting threads).
    #[test]
    fn the_environment_goes_through_the_same_check() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                pairs
                    .iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(super::from_vars(env(&[])).unwrap(), None);
        assert_eq!(
            super::from_vars(env(&[("OMP_NUM_THREADS", "4,2")])).unwrap(),
            Some(4)
        );
        // rayon's own variable wins over OpenMP's; an empty one counts as unset.
        let both = env(&[("RAYON_NUM_THREADS", "3"), ("OMP_NUM_THREADS", "5")]);
        assert_eq!(super::from_vars(both).unwrap(), Some(3));
        let empty = env(&[("RAYON_NUM_THREADS", " "), ("OMP_NUM_THREADS", "5")]);
        assert_eq!(super::from_vars(empty).unwrap(), Some(5));
        for (name, bad) in [
            ("RAYON_NUM_THREADS", "100000"),
            ("OMP_NUM_THREADS", "50000"),
            ("OMP_NUM_THREADS", "0"),
            ("RAYON_NUM_THREADS", "-1"),
            ("RAYON_NUM_THREADS", "many"),
        ] {
            let get = move |k: &str| (k == name).then(|| bad.to_string());
            let e = super::from_vars(get).unwrap_err().to_string();
            assert!(e.contains(name) && e.contains("1024"), "{e}");
        }
    }
}
