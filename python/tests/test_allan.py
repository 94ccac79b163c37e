"""sagnac.allan against allantools 2024.6 on the same arrays, numpy conventions, no copies."""

import gzip

import allantools
import numpy as np
import pytest

import sagnac

KINDS = {
    "oadev": allantools.oadev,
    "adev": allantools.adev,
    "mdev": allantools.mdev,
    "ohdev": allantools.ohdev,
    "totdev": allantools.totdev,
}

# Both libraries evaluate the same sums in f64; the differences are rounding in a different
# summation order (sagnac's θ has its mean removed), ≲ 1e-12 relative on these records.
RTOL = 1e-9


def record(rng, n=4000):
    """White rate noise plus a random walk and an offset: every τ has a non-trivial value."""
    return 0.3 + rng.normal(0.0, 1.0, n) + np.cumsum(rng.normal(0.0, 0.02, n))


@pytest.mark.parametrize("kind", sorted(KINDS))
@pytest.mark.parametrize("taus", ["octave", "decade"])
def test_equals_allantools(rng, kind, taus):
    y = record(rng)
    r = sagnac.allan(y, rate=50.0, kind=kind, taus=taus)
    t, dev, _, n = KINDS[kind](y, rate=50.0, data_type="freq", taus=taus)
    # allantools may stop at a different largest τ: compare the common ones.
    common = np.intersect1d(np.round(r.tau, 9), np.round(t, 9))
    assert len(common) >= 5
    ours = np.isin(np.round(r.tau, 9), common)
    theirs = np.isin(np.round(t, 9), common)
    np.testing.assert_allclose(r.dev[ours], dev[theirs], rtol=RTOL, atol=0)
    if kind != "totdev":
        np.testing.assert_array_equal(r.n[ours], n[theirs])


def test_result_arrays_and_interval(rng):
    y = record(rng)
    r = sagnac.allan(y, 10.0, ci=0.95)
    assert r.kind == "oadev" and r.ci == 0.95 and len(r) == len(r.tau)
    for a in (r.tau, r.dev, r.dev_lo, r.dev_hi, r.edf):
        assert a.dtype == np.float64 and a.ndim == 1
    assert r.m.dtype == np.uint64
    np.testing.assert_allclose(r.tau, r.m / 10.0)
    assert np.all(r.dev_lo < r.dev) and np.all(r.dev < r.dev_hi)
    wider = sagnac.allan(y, 10.0, ci=0.99)
    assert np.all(wider.dev_hi > r.dev_hi)


def test_explicit_taus(rng):
    y = record(rng)
    r = sagnac.allan(y, 100.0, taus=[0.01, 0.1, 1.0])
    np.testing.assert_allclose(r.tau, [0.01, 0.1, 1.0])
    np.testing.assert_array_equal(r.m, [1, 10, 100])


def test_dtypes(rng):
    y = record(rng)
    f64 = sagnac.allan(y, 1.0)
    f32 = sagnac.allan(y.astype(np.float32), 1.0)
    # float32 is read as float32: equal to the float64 analysis of the same (rounded) values.
    np.testing.assert_allclose(f32.dev, sagnac.allan(y.astype(np.float32).astype(np.float64), 1.0).dev, rtol=1e-12)
    codes = np.round(y * 100).astype(np.int16)
    exact = sagnac.allan(codes, 1.0)
    assert exact.exact and not f64.exact
    np.testing.assert_allclose(exact.dev, sagnac.allan(codes.astype(np.float64), 1.0).dev, rtol=1e-10)
    lst = sagnac.allan(list(y), 1.0)
    np.testing.assert_array_equal(lst.dev, f64.dev)


def test_bad_input_is_a_clear_error(rng):
    y = record(rng)
    with pytest.raises(ValueError, match="1-D"):
        sagnac.allan(np.stack([y, y], axis=1), 1.0)
    bad = y.copy()
    bad[17] = np.nan
    with pytest.raises(ValueError, match="sample 17 is NaN"):
        sagnac.allan(bad, 1.0)
    with pytest.raises(ValueError, match="kind"):
        sagnac.allan(y, 1.0, kind="xdev")
    with pytest.raises(ValueError, match="rate"):
        sagnac.allan(y, 0.0)
    with pytest.raises(TypeError, match="real numbers"):
        sagnac.allan(y.astype(np.complex128), 1.0)
    with pytest.raises(ValueError):
        sagnac.allan(y, 1.0, taus=[1e9])


def test_arrays_are_not_copied_on_the_way_in(rng):
    y = record(rng)
    # The estimators read the caller's buffer itself...
    assert sagnac._sagnac._input_pointer(y) == y.ctypes.data
    f = y.astype(np.float32)
    assert sagnac._sagnac._input_pointer(f) == f.ctypes.data
    # ... also when it is read-only (a memory-mapped file, a broadcast) ...
    y.flags.writeable = False
    assert sagnac._sagnac._input_pointer(y) == y.ctypes.data
    before = y.copy()
    sagnac.allan(y, 1.0)
    np.testing.assert_array_equal(y, before)
    # ... and a strided view is made contiguous once (it has to be).
    view = y[::2]
    assert sagnac._sagnac._input_pointer(view) != view.ctypes.data


def test_adis16405_recording_against_allantools_and_avar(reference_data):
    """The real ADIS16405 static recording (1e6 samples at 100 Hz): sagnac equals allantools
    to 1e-9 and the avar package's stored curve to 1e-5 (its README: avar carries ~1e-6
    numerical noise)."""
    folder = reference_data / "adis16405_static"
    with gzip.open(folder / "adis16405_imu1_100Hz.csv.gz", "rt") as f:
        y = np.loadtxt(f, delimiter=",", skiprows=3, usecols=0)
    assert y.shape == (1_000_000,)
    r = sagnac.allan(y, 100.0)
    t, dev, _, _ = allantools.oadev(y, rate=100.0, data_type="freq", taus="octave")
    k = min(len(t), len(r.tau))
    np.testing.assert_allclose(r.tau[:k], t[:k])
    np.testing.assert_allclose(r.dev[:k], dev[:k], rtol=RTOL)
    av = np.loadtxt(folder / "adis_av_Gyro_X.csv", delimiter=",", skiprows=2)
    r2 = sagnac.allan(y, 100.0, taus=list(av[:, 0]))
    np.testing.assert_allclose(r2.dev, av[:, 2], rtol=1e-5)
