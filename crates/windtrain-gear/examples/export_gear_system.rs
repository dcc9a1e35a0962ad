//! Export the paper's gearbox as a plain linear system for the SciPy peer
//! (`scripts/peers/gear/scipy_peer.py`): M (diagonal), K, C, the constant load, the
//! transmission-error forcing per harmonic, the static start state and the Rust result after
//! `T` seconds at the automatic step. Usage: `cargo run --release -p windtrain-gear --example
//! export_gear_system -- OUT.json [T_s]`.

#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use windtrain_core::Progress;
use windtrain_gear::{
    GearModel, GearSimConfig, GearboxConfig, MeshKind, Side, TorqueSeries, simulate,
};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "gear_system.json".into());
    let t_end: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let cfg = GearboxConfig::default();
    let m = GearModel::new(&cfg).unwrap();
    let n = m.dofs();
    let lay = m.layout;
    let torque = cfg.nominal_carrier_torque_n_m();
    let k = m.stiffness_matrix();
    let c = m.damping_matrix();
    let w = m.mesh_frequency_rad_s;
    // F(t) = F0 + sum_l Fc_l cos(l w t) + Fs_l sin(l w t), with F_te = sum_j (k_j e_j + c_j e_j') v_j.
    let mut f0 = vec![0.0; n];
    f0[lay.carrier() + 3] = torque;
    for s in Side::BOTH {
        f0[lay.sun(s) + 3] = -torque / m.geometry.ratio / 2.0;
    }
    let nh = cfg.te_sun_planet_m.len().max(cfg.te_ring_planet_m.len());
    let mut fc = vec![vec![0.0; n]; nh];
    let mut fs = vec![vec![0.0; n]; nh];
    for mk in MeshKind::BOTH {
        for s in Side::BOTH {
            for p in 0..lay.planets {
                let v = m.mesh_vector(mk, s, p);
                let (kj, cj) = m.mesh_stiffness_damping(mk, s, p);
                for (l, &(a, b)) in m
                    .transmission_error_coefficients(mk, s, p)
                    .iter()
                    .enumerate()
                {
                    let lw = (l + 1) as f64 * w;
                    // k (a cos + b sin) + c lw (-a sin + b cos)
                    let cc = kj * a + cj * lw * b;
                    let ss = kj * b - cj * lw * a;
                    for i in 0..n {
                        fc[l][i] += cc * v[i];
                        fs[l][i] += ss * v[i];
                    }
                }
            }
        }
    }
    let sim = GearSimConfig {
        duration_s: t_end,
        transient_s: 0.0,
        output_rate_hz: 1000.0,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let r = simulate(&m, &TorqueSeries::constant(torque), &sim, &Progress::new()).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let q0: Vec<f64> = r.displacement.iter().map(|d| d[0]).collect();
    let rows = |a: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| (0..n).map(|j| a[(i, j)]).collect())
            .collect()
    };
    let json = serde_json::json!({
        "n": n,
        "mass": m.mass_diagonal(),
        "k": rows(&k),
        "c": rows(&c),
        "f0": f0,
        "fc": fc,
        "fs": fs,
        "mesh_frequency_rad_s": w,
        "q0": q0,
        "t_end_s": t_end,
        "rust_final_q": r.final_displacement,
        "rust_step_s": r.step_s,
        "rust_step_count": r.step_count,
        "rust_wall_s": wall,
    });
    std::fs::write(&out, serde_json::to_string(&json).unwrap()).unwrap();
    eprintln!(
        "wrote {out}: {} steps of {:.4e} s in {wall:.3} s",
        r.step_count, r.step_s
    );
}
