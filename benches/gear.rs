//! Criterion benches of the gear stage: 20 s of simulated time of the paper's gearbox at the
//! automatic RK4 step on one core (target: under 0.5 s), plus model set-up and modes, and one
//! 600 s campaign case (turbulent torque at the 0.01 s aero step, 200 Hz output, load sharing at
//! every step) for both integrators, RK4 and the exact discretisation.
//! `WINDTRAIN_BENCH_QUICK=1` replaces the 600 s cases by 20 s ones.
//! Figures and peer ratios: docs/performance.md.

use criterion::{Criterion, criterion_group, criterion_main};
use windtrain_core::Progress;
use windtrain_gear::{
    GearIntegrator, GearModel, GearSimConfig, GearboxConfig, NoRecorder, TorqueSeries, integrate,
    simulate,
};

#[path = "../crates/windtrain-gear/examples/support/turbulent_torque.rs"]
mod turbulent_torque;
use turbulent_torque::turbulent_torque;

/// One campaign case of `duration_s` with either integrator (no recorder: the integration and
/// load sharing alone).
fn campaign_case(c: &mut Criterion, duration_s: f64) {
    let cfg = GearboxConfig::default();
    let model = match GearModel::new(&cfg) {
        Ok(m) => m,
        Err(e) => panic!("default gearbox must build: {e}"),
    };
    let torque = turbulent_torque(0.8 * cfg.nominal_carrier_torque_n_m(), duration_s);
    let mut g = c.benchmark_group("gear_campaign_case");
    g.sample_size(10);
    for integrator in [GearIntegrator::Rk4, GearIntegrator::Exact] {
        let sim = GearSimConfig {
            duration_s,
            transient_s: 5.0,
            output_rate_hz: 200.0,
            integrator,
            ..Default::default()
        };
        let name = format!("integrate_{duration_s}s_{integrator:?}").to_lowercase();
        g.bench_function(name, |b| {
            b.iter(|| {
                integrate(
                    &model,
                    &torque,
                    &sim,
                    &Progress::new(),
                    None,
                    &mut NoRecorder,
                )
                .map(|r| r.step_count)
            })
        });
    }
    g.finish();
}

fn gear(c: &mut Criterion) {
    let cfg = GearboxConfig::default();
    let model = match GearModel::new(&cfg) {
        Ok(m) => m,
        Err(e) => panic!("default gearbox must build: {e}"),
    };
    let torque = TorqueSeries::constant(cfg.nominal_carrier_torque_n_m());
    let sim = GearSimConfig {
        duration_s: 20.0,
        transient_s: 5.0,
        output_rate_hz: 1000.0,
        ..Default::default()
    };
    // One run outside the timing loop to report the step count.
    match simulate(&model, &torque, &sim, &Progress::new()) {
        Ok(r) => eprintln!(
            "gear_simulate_20s: {} steps of {:.4e} s (limit {:.4e} s), {} output samples",
            r.step_count,
            r.step_s,
            r.step_limit_s.unwrap_or(f64::NAN),
            r.time_s.len()
        ),
        Err(e) => panic!("simulation failed: {e}"),
    }
    let mut g = c.benchmark_group("gear");
    g.sample_size(10);
    g.bench_function("simulate_20s_auto_step", |b| {
        b.iter(|| simulate(&model, &torque, &sim, &Progress::new()).map(|r| r.step_count))
    });
    g.bench_function("model_new_and_modes", |b| {
        b.iter(|| {
            GearModel::new(&cfg)
                .and_then(|m| m.modes())
                .map(|v| v.len())
        })
    });
    g.bench_function("stability_limit", |b| {
        b.iter(|| windtrain_gear::stability_limit(&model).map(|l| l.limit_s))
    });
    g.finish();
    let quick = std::env::var_os("WINDTRAIN_BENCH_QUICK").is_some();
    campaign_case(c, if quick { 20.0 } else { 600.0 });
}

criterion_group!(benches, gear);
criterion_main!(benches);
