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
