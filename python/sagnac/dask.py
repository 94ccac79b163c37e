"""Monte-Carlo campaigns on a Dask cluster.

:func:`campaign` cuts a campaign into shards, runs each shard on a worker of a
``dask.distributed`` cluster (``sagnac.mc(..., shard=(i, n))``) and joins them with the merge
of ``sagnac mc merge``. Every run draws only from random streams named by (seed, unit, run),
so the result equals the single-process ``sagnac mc`` bit for bit, whatever the number of
shards, workers or the order they finish in::

    from dask.distributed import Client
    import sagnac, sagnac.dask

    client = Client("tcp://scheduler:8786")          # or Client(LocalCluster(...))
    c = sagnac.dask.campaign(client, "spec/vg910q_fleet.yaml", "static_hour",
                             units=1000, runs_per_unit=10, shards=64, out="mc/")

The workers read the spec from its path: on a cluster it must lie on a file system they
share (the campaign's identity is the hash of the spec's files, so every worker checks that
it reads the same bytes: a merge of shards of different specs is refused).
"""

from __future__ import annotations

import os
from typing import Any, Optional, Union

from . import _sagnac

__all__ = ["campaign"]


def _shard(path: str, index: int, count: int, scene: str, units: int, runs_per_unit: int,
           compensate_with: Optional[str], settings: dict) -> str:
    """One shard on a worker, returned as JSON text (exact floats, no pickled Rust state)."""
    spec = _sagnac.check(path)
    comp = _sagnac.check(compensate_with) if compensate_with else None
    s = _sagnac.mc(spec, scene, units, runs_per_unit, shard=(index, count),
                   compensate_with=comp, **settings)
    return s.to_json()


def campaign(client: Any, spec: Union[str, os.PathLike, "_sagnac.Spec"], scene: str, *,
             units: int, runs_per_unit: int = 1, shards: Optional[int] = None,
             out: Union[str, os.PathLike, None] = None,
             compensate_with: Union[str, os.PathLike, "_sagnac.Spec", None] = None,
             **settings: Any) -> "_sagnac.Campaign":
    """Run a campaign on the workers of ``client`` and merge it.

    ``spec`` (and ``compensate_with``) is a path or a :class:`sagnac.Spec` read from a file.
    ``shards`` defaults to the number of workers. ``settings`` are the keyword arguments of
    :func:`sagnac.mc` (``at``, ``taus``, ``duration``, ``seed``, ``tdot_window``). With
    ``out`` the campaign's files are written there, the same bytes as ``sagnac mc`` writes.
    Returns the :class:`sagnac.Campaign`.
    """

    def path_of(s):
        if isinstance(s, _sagnac.Spec):
            if s.path is None:
                raise ValueError("a campaign needs a spec read from a file (sagnac.check(path))")
            return os.fspath(s.path)
        return os.fspath(s)

    path = os.path.abspath(path_of(spec))
    comp = os.path.abspath(path_of(compensate_with)) if compensate_with is not None else None
    # Check the spec here first: a bad one fails with its SpecError before the cluster runs.
    _sagnac.check(path)
    if shards is None:
        shards = max(1, len(client.scheduler_info().get("workers", {})))
    shards = int(shards)
    if shards < 1:
        raise ValueError(f"shards must be at least 1, got {shards}")
    futures = [
        client.submit(_shard, path, i, shards, scene, units, runs_per_unit, comp, settings,
                      pure=False)
        for i in range(shards)
    ]
    # A worker's exception (a bad setting, a SpecError) is raised here.
    texts = client.gather(futures)
    c = _sagnac.merge([_sagnac.Shard.from_json(t) for t in texts])
    if out is not None:
        c.write(os.fspath(out))
    return c
