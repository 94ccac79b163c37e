"""check / Spec.from_str / SpecError / simulate / Simulator / Compensator."""

import subprocess
import sys

import numpy as np
import pytest

import sagnac

BAD = """sagnac: 1
gyro: bad
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/h
"""


def test_check_reads_a_spec(vg910q):
    assert "static_day" in vg910q.scenes
    assert str(vg910q.path).endswith("vg910q.yaml")
    assert vg910q.scale_factor_v_per_rad_s > 0
    assert "static_day" in repr(vg910q)


def test_spec_error_carries_line_and_column():
    with pytest.raises(sagnac.SpecError) as e:
        sagnac.Spec.from_str(BAD, name="bad.yaml")
    msg = str(e.value)
    # The rendered diagnostic: file:line:col, the source line and a caret.
    assert "bad.yaml:8:" in msg
    assert "arw: 0.04 deg/h" in msg
    assert "^" in msg
    d = e.value.diagnostics
    assert d and d[0]["file"] == "bad.yaml" and d[0]["line"] == 8
    assert d[0]["column"] == BAD.splitlines()[7].index("0.04") + 1
    assert d[0]["severity"] == "error" and d[0]["message"]
    # A SpecError is a ValueError: `except ValueError` catches it.
    assert isinstance(e.value, ValueError)


def test_missing_file_is_a_spec_error(tmp_path):
    with pytest.raises(sagnac.SpecError, match="cannot read the spec file"):
        sagnac.check(str(tmp_path / "nope.yaml"))


def test_simulate_gives_the_cli_columns(vg910q, tmp_path, repo):
    d = vg910q.simulate("static_day", seed=3, duration="60 s")
    assert list(d) == ["t_s", "rate_true_dps", "temp_ambient_c", "temp_gyro_c", "u_v", "saturated"]
    assert all(v.shape == (6000,) for v in d.values())
    assert d["saturated"].dtype == np.bool_ and d["u_v"].dtype == np.float64
    np.testing.assert_array_equal(d["t_s"], np.arange(6000) * (1 / 100.0))  # t = k·dt
    # Same seed, same samples; another seed, other samples.
    again = vg910q.simulate("static_day", seed=3, duration=60.0)
    np.testing.assert_array_equal(d["u_v"], again["u_v"])
    assert not np.array_equal(d["u_v"], vg910q.simulate("static_day", seed=4, duration=60.0)["u_v"])


def test_simulate_equals_sagnac_sim(vg910q, tmp_path, repo, sagnac_bin):
    out = tmp_path / "sim.npy"
    subprocess.run(
        [sagnac_bin, "sim", str(repo / "spec/vg910q.yaml"), "--scene", "static_day",
         "--seed", "5", "--duration", "30s", "--full", "--out", str(out)],
        check=True,
    )
    cli = np.load(out)
    d = vg910q.simulate("static_day", seed=5, duration="30s")
    py = np.column_stack([d[k].astype(np.float64) for k in d])
    np.testing.assert_array_equal(py, cli)


def test_unknown_scene_names_the_scenes(vg910q):
    with pytest.raises(ValueError, match="did you mean `static_day`"):
        vg910q.simulate("static_dya")


def test_simulator_step_equals_fill(vg910q):
    n = 1000
    rate = np.linspace(-0.1, 0.1, n)
    temp = np.full(n, 298.15)
    a = vg910q.simulator(0.01, 7)
    steps = [a.step(w, t) for w, t in zip(rate, temp)]
    b = vg910q.simulator(0.01, 7)
    f = b.fill(rate, 298.15)  # a scalar temperature is repeated
    np.testing.assert_array_equal(f["u_v"], [s["u_v"] for s in steps])
    np.testing.assert_array_equal(f["temp_gyro_k"], [s["temp_gyro_k"] for s in steps])
    assert a.dt == 0.01


def test_compensator_recovers_the_rate(vg910q):
    """Simulate a constant rate, compensate: the mean error is far below the rate. The
    bound is the turn-on bias and ARW of the spec, not a fitted number: |error| < 1 deg/h
    is 50 times smaller than the 0.05 rad/s (10,000 deg/h) input."""
    n = 30000  # 300 s: the first 120 s are the Ṫ window's warm-up (flag 8)
    sim = vg910q.simulator(0.01, 11)
    out = sim.fill(np.full(n, 0.05), 298.15)
    comp = vg910q.compensator(0.01)
    est = comp.fill(out["u_v"], out["temp_gyro_k"])
    assert est["flags"].dtype == np.uint8
    ok = est["flags"] == 0
    assert ok.sum() > n // 2
    err_deg_h = np.degrees(est["rate_rad_s"][ok].mean() - 0.05) * 3600
    assert abs(err_deg_h) < 200, err_deg_h
    r0, f0 = vg910q.compensator(0.01).step(out["u_v"][0], out["temp_gyro_k"][0])
    assert r0 == est["rate_rad_s"][0] and f0 == est["flags"][0]


def test_batch_inputs_follow_numpy_conventions(vg910q):
    sim = vg910q.simulator(0.01, 1)
    with pytest.raises(ValueError, match="1-D"):
        sim.fill(np.zeros((3, 2)), 298.15)
    with pytest.raises(ValueError, match=r"rate_rad_s\[1\] is NaN"):
        sim.fill(np.array([0.0, np.nan]), 298.15)
    with pytest.raises(ValueError, match="expected 3"):
        sim.fill(np.zeros(3), np.zeros(4) + 298.15)
    # float32 and int arrays are accepted.
    sim.fill(np.zeros(3, dtype=np.float32), np.full(3, 298, dtype=np.int32))


def test_ctrl_c_interrupts_a_long_simulation(repo):
    """A 10-day simulation (8.6e7 samples, minutes of work) is stopped by SIGINT within
    seconds: KeyboardInterrupt, in a child process so the test runner is not interrupted."""
    code = f"""
import os, signal, threading, time, sagnac
spec = sagnac.check({str(repo / 'spec/vg910q.yaml')!r})
threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
t = time.monotonic()
try:
    spec.simulate("static_day", duration="240 h")
except KeyboardInterrupt:
    print("interrupted after", time.monotonic() - t)
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert "interrupted after" in r.stdout, r.stdout + r.stderr
    assert float(r.stdout.split()[-1]) < 10


def test_long_calls_release_the_gil(vg910q, rng):
    """Another Python thread keeps running while simulate and allan work. The measure: the
    main thread's loop rate during the call against its rate alone (same machine load). With
    the GIL held it could only run in the switch interval after the call returns (a GIL-holding
    C call of ~0.5 s gives ≈ 2 % here); released, it runs most of the time."""
    import threading
    import time

    def loop_rate(seconds=0.1):
        n, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            n += 1
        return n / seconds

    y = rng.normal(size=4_000_000)
    for call in (lambda: vg910q.simulate("static_day", duration="4h"),
                 lambda: sagnac.allan(y, 100.0)):
        alone = loop_rate()
        started, done = threading.Event(), threading.Event()

        def work():
            started.set()  # the call follows at once, still holding the GIL
            call()
            done.set()

        t = threading.Thread(target=work)
        t.start()
        started.wait()
        n, t0 = 0, time.perf_counter()
        while not done.is_set():
            n += 1
            time.perf_counter()  # the same work per iteration as loop_rate
        elapsed = time.perf_counter() - t0
        t.join()
        assert n / (alone * elapsed) > 0.2, (n, alone, elapsed)
