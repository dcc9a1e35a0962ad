//! Bit-for-bit guard of the time march: a short turbulent run (8 x 8 field, 20 s, paper turbine)
//! hashed over every output series, quasi-steady and with Oye dynamic inflow. The expected
//! hashes were recorded on the code before `simulate` was split into its parts (commit
//! `bde026a`); any change of arithmetic order shows here. A refactor must keep them; a deliberate
//! physics change must re-record them and say so in its commit.
#![allow(clippy::unwrap_used)]

use windtrain_aero::{AeroRunConfig, AeroTimeSeries, Turbine, simulate};
use windtrain_core::Progress;
use windtrain_wind::{WindConfig, generate};

/// FNV-1a over the bit patterns of the values.
fn fnv(h: &mut u64, xs: &[f64]) {
    for x in xs {
        for b in x.to_bits().to_le_bytes() {
            *h ^= b as u64;
            *h = h.wrapping_mul(0x100_0000_01b3);
        }
    }
}

fn hash(ts: &AeroTimeSeries) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for s in [
        &ts.time_s,
        &ts.azimuth_rad,
        &ts.hub_torque_n_m,
        &ts.rotor_thrust_n,
        &ts.power_w,
        &ts.hub_force_y_n,
        &ts.hub_force_z_n,
        &ts.hub_moment_y_n_m,
        &ts.hub_moment_z_n_m,
        &ts.hub_wind_speed_m_s,
    ] {
        fnv(&mut h, s);
    }
    for b in ts.blade_torque_n_m.iter().chain(&ts.blade_thrust_n) {
        fnv(&mut h, b);
    }
    if let Some(e) = &ts.elements {
        for s in [&e.alpha_rad, &e.a, &e.a_prime, &e.fn_n_per_m, &e.ft_n_per_m] {
            fnv(&mut h, s);
        }
    }
    h
}

#[test]
fn turbulent_run_is_bit_identical_to_the_recorded_one() {
    let t = Turbine::paper().unwrap();
    let cfg = WindConfig {
        grid_ny: 8,
        grid_nz: 8,
        duration_s: 30.0,
        hub_height_m: t.hub_height_m,
        seed: 7,
        ..Default::default()
    };
    let field = generate(&cfg, &Progress::new()).unwrap();
    let mut got = Vec::new();
    for dynamic in [false, true] {
        let run = AeroRunConfig {
            dt_s: 0.02,
            duration_s: 20.0,
            dynamic_inflow: dynamic,
            record_elements: true,
            ..Default::default()
        };
        let ts = simulate(&t, &field, &run, &Progress::new()).unwrap();
        let n = ts.len() - 1;
        println!(
            "dynamic {dynamic}: hash {:#018x}; last torque {:e} N m, thrust {:e} N",
            hash(&ts),
            ts.hub_torque_n_m[n],
            ts.rotor_thrust_n[n]
        );
        got.push(hash(&ts));
    }
    assert_eq!(got, EXPECTED);
}

const EXPECTED: [u64; 2] = [0x3d4f_14e8_6fb9_67b4, 0xe3eb_76ea_8aa6_6e2d];
