//! Running work on a rayon pool of a chosen size, never touching the global pool.

/// Run `f` inside a rayon pool with `n_threads` threads (`None`: rayon's default, which honours
/// `RAYON_NUM_THREADS`). Falls back to running `f` on the current thread if a pool cannot be built.
pub fn with_threads<R, F>(n_threads: Option<usize>, f: F) -> R
where
    F: FnOnce() -> R + Send,
    R: Send,
{
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = n_threads {
        builder = builder.num_threads(n.max(1));
    }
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
}
