"""Shared fixtures of the sagnac Python tests (run by `cargo test --workspace` through
tests/python.rs, or directly: `pytest python/tests` with the wheel installed)."""

import os
import pathlib

import numpy as np
import pytest

import sagnac

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture(scope="session")
def vg910q():
    return sagnac.check(str(REPO / "spec" / "vg910q.yaml"))


@pytest.fixture(scope="session")
def reference_data():
    """The shared reference recordings (never copied into the repository): the folder named
    by SAGNAC_REFERENCE_DATA, else ../shared/reference-data beside the repository."""
    env = os.environ.get("SAGNAC_REFERENCE_DATA")
    where = pathlib.Path(env) if env else REPO.parent / "shared" / "reference-data"
    if not where.is_dir():
        pytest.skip(f"reference data not found at {where} (set SAGNAC_REFERENCE_DATA)")
    return where


@pytest.fixture()
def rng():
    return np.random.default_rng(20261215)


@pytest.fixture(scope="session")
def sagnac_bin():
    """The `sagnac` CLI binary (tests/python.rs passes SAGNAC_BIN); skipped when unknown."""
    exe = os.environ.get("SAGNAC_BIN")
    if not exe or not os.path.exists(exe):
        pytest.skip("SAGNAC_BIN is not set (tests/python.rs sets it to the CLI binary)")
    return exe
