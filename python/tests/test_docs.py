"""Every ```python block of docs/python.md runs, in order, in one namespace."""

import os
import re

import pytest


def test_the_walk_through_runs(repo, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    pytest.importorskip("dask.distributed")
    text = (repo / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 5
    # From a scratch folder that sees the repository's spec/ (outputs stay out of the repo).
    os.symlink(repo / "spec", tmp_path / "spec")
    monkeypatch.chdir(tmp_path)
    ns = {}
    for i, code in enumerate(blocks):
        exec(compile(code, f"docs/python.md block {i + 1}", "exec"), ns)
    assert (tmp_path / "allan.svg").stat().st_size > 1000
    assert (tmp_path / "mc-dask" / "summary.json").exists()
