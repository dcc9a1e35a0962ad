//! Manual timing of the default field (run with `--ignored --nocapture`; not an assertion).
#![allow(clippy::unwrap_used, clippy::needless_range_loop)]

use windtrain_wind::*;

#[test]
#[ignore]
fn time_default_paths() {
    for (spec, coh) in [
        (SpectrumModel::Paper, CoherenceModel::PaperProduct),
        (SpectrumModel::Iec, CoherenceModel::Iec),
        (SpectrumModel::Paper, CoherenceModel::PaperDavenport),
    ] {
        let cfg = WindConfig {
            spectrum: spec,
            coherence: coh,
            ..WindConfig::default()
        };
        let t = std::time::Instant::now();
        let f = generate(&cfg, &windtrain_core::Progress::new()).unwrap();
        println!(
            "{coh:?}: {:.2} s  {:?}",
            t.elapsed().as_secs_f64(),
            f.report()
        );
        println!("{:?}", f.hub_statistics());
    }
}

#[test]
#[ignore]
fn time_hub_and_tower_points() {
    // 80 m grid, 60 s: grid alone (kronecker) vs grid + hub + tower points (dense), 16 x 16 and
    // the paper's 32 x 32.
    for (n, hub, tower) in [
        (16, false, 0),
        (16, true, 8),
        (32, false, 0),
        (32, true, 10),
    ] {
        let cfg = WindConfig {
            grid_ny: n,
            grid_nz: n,
            duration_s: 60.0,
            hub_point: hub,
            tower_points: tower,
            ..WindConfig::default()
        };
        let t = std::time::Instant::now();
        let f = generate(&cfg, &windtrain_core::Progress::new()).unwrap();
        println!(
            "{n}x{n} hub {hub} tower {tower}: {:.3} s path {} extra {}",
            t.elapsed().as_secs_f64(),
            f.report().path,
            f.report().extra_points
        );
    }
}
