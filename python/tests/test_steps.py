"""identify / calibrate / compensate / compare / plan: equal to the CLI on the same data."""

import subprocess

import numpy as np
import pytest

import sagnac

DEG = 180 / np.pi


def cli(sagnac_bin, repo, *args):
    r = subprocess.run([sagnac_bin, *map(str, args)], cwd=repo, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


@pytest.fixture(scope="module")
def static_2h(vg910q):
    d = vg910q.simulate("static_day", seed=9, duration="2h")
    return d["u_v"] / vg910q.scale_factor_v_per_rad_s * DEG  # deg/s


def test_identify_finds_the_spec_arw(vg910q, static_2h):
    fit = sagnac.identify(static_2h, rate=100.0)
    n = fit.terms["N"]
    assert n["unit"] == "deg/sqrt(h)" and n["identified"]
    # The spec's N (0.04 deg/√h) lies inside the fit's 95 % interval (deterministic seed).
    assert n["ci95"][0] <= 0.04 <= n["ci95"][1], n
    assert "N" in fit.report() and fit.chi2_red > 0


def test_identify_writes_the_spec_the_cli_writes(vg910q, static_2h, sagnac_bin, repo, tmp_path):
    rec = tmp_path / "rec.npy"
    np.save(rec, static_2h)
    out = tmp_path / "out.yaml"
    cli(sagnac_bin, repo, "identify", rec, "--rate", "100", "--spec", "spec/vg910q.yaml", "--out", out)
    fit = sagnac.identify(static_2h, rate=100.0)
    text = fit.to_yaml(vg910q, note="identified by sagnac identify from rec.npy")
    assert text == out.read_text()
    sagnac.Spec.from_str(text)  # and it checks


@pytest.fixture(scope="module")
def chamber(vg910q, tmp_path_factory):
    d = vg910q.simulate("thermal_chamber")
    path = tmp_path_factory.mktemp("chamber") / "chamber.csv"
    cols = ["t_s", "rate_true_dps", "temp_ambient_c", "temp_gyro_c", "u_v", "saturated"]
    np.savetxt(path, np.column_stack([d[c].astype(float) for c in cols]), delimiter=",",
               header=",".join(cols), comments="", fmt="%.17g")
    return d, path


def test_calibrate_equals_sagnac_calibrate(vg910q, chamber, sagnac_bin, repo, tmp_path):
    d, csv = chamber
    cal = sagnac.calibrate(vg910q, d["t_s"], d["rate_true_dps"], d["u_v"], d["temp_gyro_c"])
    out = tmp_path / "cal.yaml"
    cli(sagnac_bin, repo, "calibrate", "spec/vg910q.yaml", csv, "--out", out)
    assert cal.to_yaml(vg910q, note="fitted by sagnac calibrate from chamber.csv") == out.read_text()
    c = cal.coefficients["b_T[1]"]
    assert c["unit"] == "deg/h/K" and c["std_err"] > 0
    assert "b_T[0]" in cal.report()


def test_compensate_equals_the_compensator(vg910q, chamber):
    d, _ = chamber
    r = sagnac.compensate(vg910q, d["u_v"], d["temp_gyro_c"], rate=10.0)
    step = vg910q.compensator(0.1).fill(d["u_v"], d["temp_gyro_c"] + 273.15)
    np.testing.assert_array_equal(r["rate_dps"], step["rate_rad_s"] * DEG)
    np.testing.assert_array_equal(r["flags"], step["flags"])


def test_compare_equals_sagnac_compare(vg910q, static_2h, sagnac_bin, repo, tmp_path):
    u = vg910q.simulate("static_day", seed=9, duration="2h")["u_v"]
    rec = tmp_path / "u.npy"
    np.save(rec, u)
    c = sagnac.compare(vg910q, u, rate=100.0)
    assert c["tau"].shape == c["inside"].shape and c["inside"].dtype == np.bool_
    # Same model, another seed: at 95 % about one octave in twenty falls outside by chance;
    # P(≥ 4 of ~15 outside) < 1 % (binomial), and the seed is fixed.
    assert (~c["inside"]).sum() < 4
    out = cli(sagnac_bin, repo, "compare", "spec/vg910q.yaml", rec, "--rate", "100", "--output", "0")
    assert out.endswith(c["text"])


def test_plan_equals_sagnac_plan(vg910q, sagnac_bin, repo):
    assert sagnac.plan(vg910q, "static_day") == cli(sagnac_bin, repo, "plan", "spec/vg910q.yaml", "--scene", "static_day")
    with pytest.raises(ValueError, match="no scene"):
        sagnac.plan(vg910q, "nowhere")
