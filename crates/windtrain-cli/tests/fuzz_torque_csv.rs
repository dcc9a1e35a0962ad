//! Fuzz test of the torque CSV reader of `gear simulate --torque FILE` (two columns, time in s
//! and carrier torque in N m): mutated copies of small series (comma, semicolon and tab
//! separated, with a header and comments) must give a checked series of finite, strictly
//! increasing times and finite torques, or an error naming the file; never a panic. Budget and
//! replay: docs/fuzzing.md.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../../../tests/support/mutate.rs"]
mod mutate;

#[global_allocator]
static ALLOC: mutate::CappedAlloc = mutate::CappedAlloc;

fn seeds() -> Vec<Vec<u8>> {
    let rows = |sep: &str| -> String {
        (0..40)
            .map(|k| {
                let t = 0.05 * k as f64;
                format!("{t:.2}{sep}{:.6e}\n", 1.2e6 + 5e4 * (t * 3.0).sin())
            })
            .collect()
    };
    vec![
        format!("time_s,torque_n_m\n{}", rows(",")).into_bytes(),
        format!(
            "\"t\";\"q\"\n# carrier torque from a rotor run\n{}",
            rows(";")
        )
        .into_bytes(),
        rows("\t").into_bytes(),
        b"0 1000000\n".to_vec(),
    ]
}

#[test]
fn fuzz_torque_csv() {
    let seeds = seeds();
    let name = "fuzz_torque.csv";
    for s in &seeds {
        windtrain_cli::parse_torque_csv(std::str::from_utf8(s).unwrap(), name).unwrap();
    }
    mutate::fuzz(
        "torque_csv",
        5000,
        |rng| {
            mutate::mutate_any(
                rng,
                &seeds,
                &["#", ",", ";", "\t", "\"", "time_s,torque_n_m"],
            )
        },
        |input| match windtrain_cli::parse_torque_csv(&String::from_utf8_lossy(input), name) {
            Ok(s) => {
                mutate::all_finite("time_s", &s.time_s)?;
                mutate::all_finite("torque_n_m", &s.torque_n_m)?;
                if s.time_s.is_empty() || s.time_s.len() != s.torque_n_m.len() {
                    return Err("accepted an empty or ragged series".into());
                }
                if s.time_s.windows(2).any(|w| w[1] <= w[0]) {
                    return Err("accepted times that do not increase".into());
                }
                Ok(true)
            }
            Err(m) if m.contains(name) => Ok(false),
            Err(m) => Err(format!("error does not name the file: {m}")),
        },
    );
}
