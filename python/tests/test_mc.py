"""sagnac.mc / merge / Shard, and the Dask campaign, against `sagnac mc` (bit for bit)."""

import filecmp
import subprocess

import numpy as np
import pytest

import sagnac

FILES = ["runs.csv", "runs.parquet", "summary.json", "theta_bands.svg"]
# A small campaign of the fleet spec: 3 units × 2 runs of 30 s (as tests/cli_mc.rs).
ARGS = dict(duration="30s", at="10s,30s", taus=[1.0])


@pytest.fixture(scope="module")
def fleet(repo):
    return sagnac.check(str(repo / "spec/vg910q_fleet.yaml"))


@pytest.fixture(scope="module")
def cli_campaign(repo, sagnac_bin, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    subprocess.run(
        [sagnac_bin, "mc", "spec/vg910q_fleet.yaml", "--scene", "static_hour", "--duration", "30s",
         "--units", "3", "--runs-per-unit", "2", "--at", "10s,30s", "--tau", "1s", "--out", str(out)],
        check=True, cwd=repo, capture_output=True,
    )
    return out


def same_files(a, b):
    for f in FILES:
        assert filecmp.cmp(a / f, b / f, shallow=False), f"{f} differs"


def test_mc_writes_what_sagnac_mc_writes(fleet, cli_campaign, tmp_path):
    c = sagnac.mc(fleet, "static_hour", 3, 2, **ARGS)
    assert len(c) == 6
    c.write(str(tmp_path))
    same_files(tmp_path, cli_campaign)
    rows = c.rows
    np.testing.assert_array_equal(rows["unit"], [0, 0, 1, 1, 2, 2])
    assert rows["unit"].dtype == np.uint64 and rows["theta_10s_deg"].dtype == np.float64
    assert c.summary["runs"] == 6 and c.identity["units"] == 3


def test_shards_merge_to_the_campaign(fleet, tmp_path):
    whole = sagnac.mc(fleet, "static_hour", 3, 2, **ARGS)
    shards = [sagnac.mc(fleet, "static_hour", 3, 2, shard=f"{i}/4", **ARGS) for i in (2, 0, 3, 1)]
    # Through JSON, as a cluster ships them.
    shards = [sagnac.Shard.from_json(s.to_json()) for s in shards]
    merged = sagnac.merge(shards)
    for k, v in whole.rows.items():
        np.testing.assert_array_equal(merged.rows[k], v)
    with pytest.raises(ValueError, match="missing"):
        sagnac.merge(shards[:3])
    other = sagnac.mc(fleet, "static_hour", 3, 2, shard=(0, 4), seed=99, **ARGS)
    with pytest.raises(ValueError, match="another campaign"):
        sagnac.merge(shards[1:] + [other])


def test_bad_settings_are_value_errors(fleet, repo):
    with pytest.raises(ValueError, match="units"):
        sagnac.mc(fleet, "static_hour", 0)
    with pytest.raises(ValueError, match="no scene"):
        sagnac.mc(fleet, "nowhere", 1)
    with pytest.raises(ValueError, match="shard"):
        sagnac.mc(fleet, "static_hour", 1, shard="3/2")
    text = (repo / "spec/vg910q_fleet.yaml").read_text()
    with pytest.raises(ValueError, match="from a file"):
        sagnac.mc(sagnac.Spec.from_str(text, base_dir=str(repo / "spec")), "static_hour", 1)


def test_dask_campaign_equals_sagnac_mc(repo, cli_campaign, tmp_path):
    """Two worker processes, three shards: the merged files equal the single process's."""
    distributed = pytest.importorskip("dask.distributed")
    import sagnac.dask

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        c = sagnac.dask.campaign(client, str(repo / "spec/vg910q_fleet.yaml"), "static_hour",
                                 units=3, runs_per_unit=2, shards=3, out=str(tmp_path), **ARGS)
        assert len(c) == 6
    same_files(tmp_path, cli_campaign)
