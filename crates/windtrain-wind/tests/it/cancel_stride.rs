//! Cancellation inside one frequency line: a cancel request set from another thread while a
//! dense (Cholesky per frequency) line runs stops that line, instead of letting it finish as the
//! per-line check alone did. The assertion is on work done after the request (lines finished),
//! never on wall time. `measure_strides` (ignored) prints the per-line cost the old stride was.

#![allow(clippy::unwrap_used)]

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use windtrain_core::Progress;
use windtrain_wind::*;

/// A dense 24 x 24 field (576 points: three Cholesky factors of a 576 x 576 matrix per line,
/// ~0.3 s) with only a few lines (nt = 8, 3 lines).
fn dense_cfg() -> WindConfig {
    WindConfig {
        grid_ny: 24,
        grid_nz: 24,
        duration_s: 0.8,
        dt_s: 0.1,
        factorisation: FactorisationPath::Dense,
        coherence: CoherenceModel::Iec,
        spectrum: SpectrumModel::Iec,
        ..WindConfig::default()
    }
}

#[test]
fn cancel_mid_line_stops_the_dense_factorisation() {
    let cfg = dense_cfg();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let p = Arc::new(Progress::new());
    let at_cancel = Arc::new(AtomicU64::new(u64::MAX));
    let watcher = {
        let (p, at_cancel) = (Arc::clone(&p), Arc::clone(&at_cancel));
        std::thread::spawn(move || {
            // As soon as the first line is done the second has just started: cancel then.
            while p.done() < 1 {
                std::hint::spin_loop();
            }
            p.cancel();
            at_cancel.store(p.done(), Ordering::SeqCst);
        })
    };
    let r = pool.install(|| generate(&cfg, &p));
    watcher.join().unwrap();
    assert!(matches!(r, Err(WindError::Cancelled(_))), "{r:?}");
    // The line running when the request came did not finish (with a check per line only, it
    // would have: done = at_cancel + 1).
    assert_eq!(p.done(), at_cancel.load(Ordering::SeqCst));
}

#[test]
fn a_cancelled_request_stops_the_inverse_fft_of_a_long_field() {
    // Kronecker lines are cheap; the inverse FFTs per point and the transposition are the bulk
    // of a long field. Cancel once the spectral stage is done (done = lines): the FFT stage
    // checks per block of 8 points (8 FFTs of nt samples, a few ms; it was per point, but a block
    // shares its cache lines of coefficients), so it never completes a component (it would add
    // one unit each).
    let cfg = WindConfig {
        grid_ny: 16,
        grid_nz: 16,
        duration_s: 400.0,
        dt_s: 0.05,
        ..WindConfig::default()
    };
    let lines = (cfg.n_steps() / 2 - 1) as u64;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let p = Arc::new(Progress::new());
    let at_cancel = Arc::new(AtomicU64::new(u64::MAX));
    let watcher = {
        let (p, at_cancel) = (Arc::clone(&p), Arc::clone(&at_cancel));
        std::thread::spawn(move || {
            while p.done() < lines {
                std::hint::spin_loop();
            }
            p.cancel();
            at_cancel.store(p.done(), Ordering::SeqCst);
        })
    };
    let r = pool.install(|| generate(&cfg, &p));
    watcher.join().unwrap();
    assert!(matches!(r, Err(WindError::Cancelled(_))), "{r:?}");
    assert!(p.done() <= at_cancel.load(Ordering::SeqCst) + 1);
    assert!(p.done() < lines + 3);
}

/// Manual measurement (`--ignored --nocapture`, release-like test profile): the cost of one
/// frequency line per path and grid, which was the cancellation stride before the checks inside
/// the line, and of one point's inverse FFT, the stride of the FFT stage now.
#[test]
#[ignore]
fn measure_strides() {
    let time = |label: &str, cfg: &WindConfig| {
        let t = std::time::Instant::now();
        let _ = windtrain_wind::synthesis::synthesise_line(cfg, 3).unwrap();
        println!(
            "{label}: one line {:.1} ms",
            t.elapsed().as_secs_f64() * 1e3
        );
    };
    for n in [16, 24, 32] {
        let cfg = WindConfig {
            grid_ny: n,
            grid_nz: n,
            ..dense_cfg()
        };
        time(&format!("dense {n}x{n}"), &cfg);
    }
    for n in [64, 256, 1024] {
        let cfg = WindConfig {
            grid_ny: n,
            grid_nz: n,
            duration_s: 0.8,
            coherence: CoherenceModel::Iec,
            spectrum: SpectrumModel::Iec,
            ..WindConfig::default()
        };
        time(&format!("circulant {n}x{n}"), &cfg);
        let cfg = WindConfig {
            coherence: CoherenceModel::PaperProduct,
            spectrum: SpectrumModel::Paper,
            ..cfg
        };
        time(&format!("kronecker {n}x{n}"), &cfg);
    }
    // The FFT stage: one component of a 64 x 64 field of 2^14 steps (1.6 GB in all), timed as a
    // whole (the old stride: checked once per component) and per point (the new one).
    let cfg = WindConfig {
        grid_ny: 64,
        grid_nz: 64,
        duration_s: 16384.0 * 0.05,
        dt_s: 0.05,
        ..WindConfig::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let f = pool.install(|| generate(&cfg, &Progress::new()).unwrap());
    let r = f.report();
    println!(
        "64x64 x {} steps: spectral {:.2} s, fft stage {:.2} s ({:.2} s per component, {:.3} ms \
         per point)",
        cfg.n_steps(),
        r.spectral_s,
        r.fft_s,
        r.fft_s / 3.0,
        r.fft_s / 3.0 / 4096.0 * 1e3
    );
}

/// Manual measurement (`--ignored --nocapture`): the time from a cancel request to the return of
/// `generate`, the stride now, on the largest lines (requests at several points of the line).
#[test]
#[ignore]
fn measure_cancel_latency() {
    let big = |n: usize, coherence, spectrum| WindConfig {
        grid_ny: n,
        grid_nz: n,
        duration_s: 0.8,
        coherence,
        spectrum,
        ..WindConfig::default()
    };
    let cases = [
        ("dense 32x32", dense_cfg_n(32)),
        (
            "circulant 1024x1024",
            big(1024, CoherenceModel::Iec, SpectrumModel::Iec),
        ),
        (
            "kronecker 1024x1024",
            big(1024, CoherenceModel::PaperProduct, SpectrumModel::Paper),
        ),
    ];
    for (label, cfg) in cases {
        let mut worst: f64 = 0.0;
        for delay_ms in [150, 400, 900, 1700] {
            let p = Arc::new(Progress::new());
            let t_cancel = Arc::new(std::sync::Mutex::new(None));
            let w = {
                let (p, t_cancel) = (Arc::clone(&p), Arc::clone(&t_cancel));
                std::thread::spawn(move || {
                    std::thread::sleep(std::time::Duration::from_millis(delay_ms));
                    *t_cancel.lock().unwrap() = Some(std::time::Instant::now());
                    p.cancel();
                })
            };
            let r = generate(&cfg, &p);
            let end = std::time::Instant::now();
            w.join().unwrap();
            if r.is_err() {
                let t = t_cancel.lock().unwrap().unwrap();
                worst = worst.max(end.duration_since(t).as_secs_f64());
            }
        }
        println!("{label}: worst cancel-to-return {:.1} ms", worst * 1e3);
    }
}

fn dense_cfg_n(n: usize) -> WindConfig {
    WindConfig {
        grid_ny: n,
        grid_nz: n,
        ..dense_cfg()
    }
}
