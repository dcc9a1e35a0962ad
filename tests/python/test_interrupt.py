"""Ctrl-C stops every long call promptly with KeyboardInterrupt, in a real process.

Each call below runs for minutes uninterrupted (sizes noted). A child Python starts it, the test
sends SIGINT one second after the call is under way, and the child must report
KeyboardInterrupt, then use the module again (it is not left broken). The children run side by
side, so the whole test costs a few seconds.
"""

import os
import signal
import subprocess
import sys
import textwrap
import time

# name -> (setup, call). Uninterrupted durations on one core, measured on the CI machine class.
CALLS = {
    # 1024 points, non-separable coherence, dense factorisation: ~0.3 s per frequency x 3000.
    "generate_wind": (
        "",
        "windtrain.generate_wind({'grid_ny': 32, 'grid_nz': 32, 'duration_s': 600, "
        "'coherence': 'paper-davenport', 'factorisation': 'dense'}, n_threads=1)",
    ),
    # 300 000 BEM steps (~70 s).
    "Turbine.simulate": (
        "f = windtrain.generate_wind({'grid_ny': 8, 'grid_nz': 8, 'duration_s': 20}, n_threads=1)",
        "windtrain.Turbine().simulate(f, {'duration_s': 3000, 'wind_wrap': True}, n_threads=1)",
    ),
    # 4e6 table cells (~200 s).
    "Turbine.performance_table": (
        "",
        "windtrain.Turbine().performance_table(np.linspace(2, 12, 4000), np.linspace(0, 10, 1000), "
        "n_threads=1)",
    ),
    # 600 s of gear dynamics (~70 s).
    "GearModel.simulate": (
        "",
        "windtrain.GearModel().simulate(1.3e6, {'duration_s': 600, 'transient_s': 0.1}, n_threads=1)",
    ),
    # 2000 cases of the paper's gearbox over its own rotor loads.
    "sweep": (
        "",
        "windtrain.sweep({'simulation': {'duration_s': 3.0, 'transient_s': 1.0}}, "
        "{'gearbox.planet_support_n_per_m': np.linspace(1e8, 1e9, 2000)}, n_threads=1)",
    ),
    # The default design-load campaign (dozens of 600 s cases).
    "campaign": ("", "windtrain.campaign({}, out=OUT, n_threads=1)"),
    # The CLI's --full report (minutes).
    "paper.report": ("", "windtrain.paper.report(full=True, n_threads=1)"),
}

CHILD = """
import sys, time, warnings
import numpy as np
import windtrain
warnings.simplefilter("ignore")
OUT = sys.argv[1]
{setup}
print("go", flush=True)
try:
    {call}
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
# The module is usable after the interrupt.
windtrain.WindConfig(grid_ny=4)
print("alive", flush=True)
"""


def test_ctrl_c_stops_every_long_call(tmp_path):
    procs = {}
    for name, (setup, call) in CALLS.items():
        code = textwrap.dedent(CHILD).format(setup=setup, call=call)
        procs[name] = subprocess.Popen(
            [sys.executable, "-c", code, str(tmp_path / name)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            # SIGINT at its default even when the suite runs as a background job (SIG_IGN).
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
            env={**os.environ, "RAYON_NUM_THREADS": "1"},
        )
    # Each child says "go" just before its call; the signal comes once the call is under way.
    for name, p in procs.items():
        line = p.stdout.readline()
        assert line.strip() == "go", (name, line, p.stderr.read() if p.poll() is not None else "")
    time.sleep(1.0)
    sent = {}
    for name, p in procs.items():
        assert p.poll() is None, f"{name} finished before the signal: {p.communicate()}"
        p.send_signal(signal.SIGINT)
        sent[name] = time.monotonic()
    failures = []
    for name, p in procs.items():
        try:
            out, err = p.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            failures.append(f"{name}: still running 30 s after SIGINT")
            continue
        # Not a speed test: every call runs for minutes uninterrupted, so ending within the 30 s
        # allowed (on a loaded 2-core machine) shows the interrupt stopped it.
        took = time.monotonic() - sent[name]
        if "interrupted" not in out or "alive" not in out:
            failures.append(f"{name}: rc={p.returncode} after {took:.1f} s: {out!r} {err[-500:]!r}")
    assert not failures, "\n".join(failures)
    # The interrupted campaign released its output folder (no lock left behind).
    assert not (tmp_path / "campaign" / ".windtrain-output.lock").exists()
