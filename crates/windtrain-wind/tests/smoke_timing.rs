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
fn write_sample_files() {
    let cfg = WindConfig {
        grid_ny: 6,
        grid_nz: 7,
        duration_s: 12.8,
        ..WindConfig::default()
    };
    let f = generate(&cfg, &windtrain_core::Progress::new()).unwrap();
    write_any(&f, std::path::Path::new("/tmp/wt_sample.npz")).unwrap();
    write_any(&f, std::path::Path::new("/tmp/wt_sample.bts")).unwrap();
}
