"""The long-call machinery: GIL release, Ctrl-C, per-call thread pools, panics, progress bars.

These use the private hook ``_debug_spin`` (a long call that only sleeps in 10 ms steps through the
same runner as every stage) so that they do not depend on any stage; ``test_stages_runtime.py``
repeats the GIL and Ctrl-C checks on real stage calls.
"""

import _thread
import threading
import time

import pytest

import windtrain
from windtrain import _windtrain as native


def test_gil_is_released_during_a_long_call():
    ticks = 0
    stop = threading.Event()

    def ticker():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0.005)

    t = threading.Thread(target=ticker)
    t.start()
    before = ticks
    native._debug_spin(0.5)
    during = ticks - before
    stop.set()
    t.join()
    # A 0.5 s call with the GIL held would leave the ticker at most one tick (the one in
    # progress when the call started); with the GIL released it ticks ~100 times. 10 is far
    # from both, robust on a loaded machine.
    assert during >= 10


def test_keyboard_interrupt_stops_a_long_call(sigint_raises):
    timer = threading.Timer(0.2, _thread.interrupt_main)
    timer.start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        native._debug_spin(30.0)
    timer.join()
    # Not a performance check: the call asked for 30 s, so returning in well under that proves
    # the interrupt cancelled it rather than waiting for completion.
    assert time.monotonic() - start < 15.0


def test_n_threads_sets_the_pool_of_that_call():
    assert native._debug_spin(0.0, n_threads=3) == 3
    assert native._debug_spin(0.0, n_threads=1) == 1


def test_omp_num_threads_is_the_default(monkeypatch):
    monkeypatch.delenv("RAYON_NUM_THREADS", raising=False)
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    assert native._debug_spin(0.0) == 2


@pytest.mark.parametrize("bad", [0, -1, 5000])
def test_bad_n_threads_is_a_config_error_naming_it(bad):
    with pytest.raises(windtrain.ConfigError, match="n_threads") as e:
        native._debug_spin(0.0, n_threads=bad)
    assert e.value.field == "n_threads"


def test_a_rust_panic_is_a_windtrain_error_not_a_panic_exception():
    for in_runner in (True, False):
        with pytest.raises(windtrain.WindtrainError, match="internal error.*boom"):
            native._debug_panic("boom", in_runner=in_runner)


def test_progress_bar_counts_to_the_total(capsys):
    pytest.importorskip("tqdm")
    native._debug_spin(0.1, progress=True)
    err = capsys.readouterr().err
    assert "10/10" in err
