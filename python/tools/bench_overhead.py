"""Python overhead over the Rust core for the same work as the criterion benches.

    python python/tools/bench_overhead.py

For each workload: the best of N wall times of the Python call, and where the Rust side reports
its own time (run_scenario's timing_s), the best Rust-internal time of the same calls; the
difference is what the Python path adds (thread spawn, rayon pool, GIL hand-off, conversion of
the results to numpy). Compare the wall times with `cargo bench --bench study` / `--bench gear`.
"""

import time

import numpy as np

import windtrain


def best(f, n):
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        r = f()
        out.append((time.perf_counter() - t0, r))
    return min(out, key=lambda x: x[0])


def main() -> None:
    # benches/study.rs `study/run_scenario_2s_turbulent`: default scenario, 2 s, transient 0.5 s.
    s = windtrain.Scenario(
        simulation={"duration_s": 2.0, "transient_s": 0.5},
        study={"paper": {"case_duration_s": 2.0, "case_transient_s": 0.5}},
    )
    n = 10
    walls, inner = [], []
    for _ in range(n):
        t0 = time.perf_counter()
        r = windtrain.run_scenario(s)
        walls.append(time.perf_counter() - t0)
        inner.append(sum(r.timing_s.values()))
    w, i = min(walls), min(inner)
    print(f"run_scenario_2s_turbulent: python wall {w * 1e3:.1f} ms (median {np.median(walls) * 1e3:.1f}), "
          f"rust stages {i * 1e3:.1f} ms, difference {(w - i) * 1e3:.2f} ms = {(w - i) / i * 100:.1f} %")

    # benches/gear.rs `gear/simulate_20s_auto_step`: paper gearbox, nominal torque, 20 s, 1 kHz.
    m = windtrain.GearModel()
    torque = 1.5e6 / (11 * 2 * np.pi / 60)
    sim = {"duration_s": 20.0, "transient_s": 5.0, "output_rate_hz": 1000.0}
    tg, rg = best(lambda: m.simulate(torque, sim), 5)
    print(f"gear simulate_20s_auto_step: python wall {tg * 1e3:.1f} ms, {rg['step_count']} steps")

    # The fixed cost of a long call: the runner with no work.
    tz, _ = best(lambda: windtrain._windtrain._debug_spin(0.0), 200)
    print(f"empty long call (thread + rayon pool + GIL hand-off): {tz * 1e6:.0f} us")


if __name__ == "__main__":
    main()
