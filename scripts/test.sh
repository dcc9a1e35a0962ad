#!/usr/bin/env bash
# Every test of windtrain, Rust and Python, from a fresh checkout: formatting, clippy, cargo test
# (numerics built optimised, see [profile.test]), every criterion bench run once in its test mode
# (release build, short fields), the Python module built by maturin into a local virtual
# environment (.venv) with its test dependencies, pytest, and mypy's stubtest.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }
start=$(date +%s)

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "cargo test"
cargo test --workspace

step "benches, each run once (criterion --test; WINDTRAIN_BENCH_QUICK=1 skips the 600 s wind fields)"
WINDTRAIN_BENCH_QUICK=1 cargo bench --benches --quiet -- --test

step "Python module: venv, pip install .[test]"
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet ".[test]"

step "pytest"
.venv/bin/python -m pytest -q tests/python

step "mypy stubtest (the .pyi matches the native module)"
.venv/bin/python -m mypy.stubtest windtrain._windtrain --ignore-missing-stub 2>&1 | tail -n 20

echo
echo "all tests passed in $(( $(date +%s) - start )) s"
