"""Shared fixtures: the Rust CLI binary (for results-equal-the-CLI tests) and the repository root."""

import json
import os
import shutil
import signal
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _find_cli() -> Path | None:
    env = os.environ.get("WINDTRAIN_CLI")
    if env:
        return Path(env)
    candidates = [ROOT / "target" / "release" / "windtrain", ROOT / "target" / "debug" / "windtrain"]
    found = [c for c in candidates if c.is_file() and os.access(c, os.X_OK)]
    if found:
        # The most recently built binary is the one matching the current sources.
        return max(found, key=lambda p: p.stat().st_mtime)
    which = shutil.which("windtrain")
    return Path(which) if which else None


class Cli:
    """Run the windtrain CLI and parse its JSON output."""

    def __init__(self, exe: Path):
        self.exe = exe

    def run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        p = subprocess.run([str(self.exe), *args], capture_output=True, text=True, timeout=600)
        if check and p.returncode != 0:
            raise AssertionError(f"windtrain {' '.join(args)} failed: {p.stderr}")
        return p

    def json(self, *args: str) -> dict:
        return json.loads(self.run(*args, "--format", "json", "--quiet").stdout)


@pytest.fixture(scope="session")
def cli() -> Cli:
    exe = _find_cli()
    if exe is None:
        pytest.skip(
            "the windtrain CLI binary is not built (cargo build, or set WINDTRAIN_CLI); "
            "the CLI-equality tests need it"
        )
    return Cli(exe)


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def tiny():
    """A scenario small enough for tests: 1.5 s, an 8 x 8 wind grid, 2-point paper grids.

    The physics is tested in the Rust crates; here the numbers only need to be real and
    reproducible, so the sizes are the smallest the stages accept comfortably.
    """
    import windtrain

    return windtrain.Scenario(
        simulation={"duration_s": 1.5, "transient_s": 0.5},
        wind={"grid_ny": 8, "grid_nz": 8},
        study={
            "paper": {
                "case_duration_s": 1.0,
                "case_transient_s": 0.3,
                "grid_points": 2,
                "seeds": 2,
            }
        },
    )


@pytest.fixture
def sigint_raises():
    """Ctrl-C (SIGINT) raises KeyboardInterrupt for the duration of the test.

    A process started as a background job of a non-interactive shell (as CI may start the suite)
    inherits SIGINT ignored, and Python then installs no handler, so `_thread.interrupt_main` would
    do nothing. Install Python's default handler explicitly and restore the old one afterwards.
    """
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)



@pytest.fixture(autouse=True)
def _each_warning_anew():
    """windtrain shows each warning message once per process; a test that checks a warning must
    not depend on whether an earlier test already triggered the same message."""
    from windtrain import _warnings

    _warnings._forget()
    yield
