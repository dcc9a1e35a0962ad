//! Eq. 41 on a short run: the relative contributions of turbulence, tower shadow and wind shear
//! to planet 1's ring-planet load sharing, under the paper's definition and the robust one.
//!
//! `cargo run --release --example contribution_rates`

use windtrain::core::Progress;
use windtrain::paper::analyses::{contribution_analysis, effect_runs};
use windtrain::study::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut scenario = Scenario::default();
    scenario.simulation.duration_s = 6.0;
    scenario.simulation.transient_s = 1.0;
    let runs = effect_runs(&scenario, &Progress::new())?;
    let c = contribution_analysis(&runs)?;
    for s in &c.signals {
        println!(
            "{}: paper {:.1} / {:.1} / {:.1} %  robust {:.1} / {:.1} / {:.1} %  integrated {:.1} / {:.1} / {:.1} %  (turbulence / tower shadow / wind shear)",
            s.signal,
            s.paper.mean_pct.turbulence,
            s.paper.mean_pct.tower_shadow,
            s.paper.mean_pct.wind_shear,
            s.robust.mean_pct.turbulence,
            s.robust.mean_pct.tower_shadow,
            s.robust.mean_pct.wind_shear,
            s.integrated_pct.turbulence,
            s.integrated_pct.tower_shadow,
            s.integrated_pct.wind_shear,
        );
    }
    Ok(())
}
