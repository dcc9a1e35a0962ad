//! Criterion benches of the study stage: one short scenario end to end (wind -> aero -> gear), and
//! a stiffness-grid sweep on 1 and 2 threads (its parallel scaling). Figures in
//! docs/performance.md.

use criterion::{Criterion, criterion_group, criterion_main};
use windtrain::core::{Progress, with_threads};
use windtrain::paper::analyses::{K_SUN, stiffness_grid};
use windtrain::study::{Scenario, run_scenario};

fn short() -> Scenario {
    let mut s = Scenario::default();
    s.simulation.duration_s = 2.0;
    s.simulation.transient_s = 0.5;
    s.study.paper.case_duration_s = 2.0;
    s.study.paper.case_transient_s = 0.5;
    s
}

fn end_to_end(c: &mut Criterion) {
    let s = short();
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    g.bench_function("run_scenario_2s_turbulent", |b| {
        b.iter(|| run_scenario(&s, &Progress::new()).map(|r| r.load_sharing.rp_left.global_sl))
    });
    let k = [1e6, 1e7, 1e8, 1e9];
    for threads in [1usize, 2] {
        g.bench_function(format!("stiffness_grid_4x4_2s_{threads}_threads"), |b| {
            b.iter(|| {
                with_threads(Some(threads), || {
                    stiffness_grid(&s, K_SUN, &k, &k, None, false, &Progress::new())
                        .map(|g| g.sl_rp_left[0][0])
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, end_to_end);
criterion_main!(benches);
