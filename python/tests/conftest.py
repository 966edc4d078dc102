"""Shared fixtures: the repository root and the xtask binary (the Rust side the bindings are
compared with: `XTASK`, or target/debug/xtask as CI builds it)."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def xtask():
    """Runs the xtask binary: xtask(*args) -> stdout text."""
    exe = os.environ.get("XTASK") or str(ROOT / "target" / "debug" / "xtask")
    if not os.access(exe, os.X_OK):
        pytest.skip(f"no xtask binary at {exe} (set XTASK)")

    def run(*args):
        return subprocess.run([exe, *map(str, args)], check=True, capture_output=True, text=True, cwd=ROOT).stdout

    return run


@pytest.fixture
def rng():
    return np.random.default_rng(20261222)
