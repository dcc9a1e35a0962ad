//! A small version of the paper's figs 12-13: global load sharing over a 3 x 3 grid of sun and
//! planet support stiffness, with wind shear and tower shadow and no turbulence, in parallel.
//!
//! `cargo run --release --example stiffness_sweep`

use windtrain::core::{Progress, with_threads};
use windtrain::paper::analyses::{K_SUN, log_space, stiffness_grid};
use windtrain::study::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut scenario = Scenario::default();
    scenario.study.paper.case_duration_s = 3.0;
    scenario.study.paper.case_transient_s = 1.0;
    let k = log_space(1e6, 1e9, 3);
    let grid = with_threads(None, || {
        stiffness_grid(&scenario, K_SUN, &k, &k, None, false, &Progress::new())
    })?;
    println!("SL_rp^L over (K_s columns, K_p rows), N/m:");
    print!("{:>10}", "");
    for ks in &grid.x_n_per_m {
        print!("{ks:>12.1e}");
    }
    println!();
    for (kp, row) in grid.y_n_per_m.iter().zip(&grid.sl_rp_left) {
        print!("{kp:>10.1e}");
        for v in row {
            print!("{v:>12.6}");
        }
        println!();
    }
    Ok(())
}
