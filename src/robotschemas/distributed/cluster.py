"""A set of local worker nodes that serve run after run (for tests, benchmarks and
the demo): starting Python worker processes once saves seconds per run.

``with LocalCluster(["w1", "w2"]) as c: c.run(text, "Plan", place={...})`` starts the
workers (``rs node NAME --connect ENDPOINT --serve``) around a Zenoh session that
listens on a free loopback port; each :meth:`LocalCluster.run` is a coordinator that
connects there.  Closing says bye to the workers and stops their processes.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from ..kernel.run import RunResult
from .join import JOIN, wait_for_nodes
from .launch import LocalNodes
from .run import run_distributed
from .transport import free_endpoint, open_session, zenoh_config

__all__ = ["LocalCluster"]


class LocalCluster:
    """Local worker nodes ``names``; ``schemas`` are the schema files of a run that
    names none; ``endpoint`` is where this process listens (default: a free loopback
    port).  A context manager."""

    def __init__(self, names: Sequence[str], *, schemas: Sequence[str] = (),
                 wait: float = 60.0, endpoint: str | None = None) -> None:
        self.names = list(names)
        self.schemas = list(schemas)
        self.endpoint = endpoint or free_endpoint()
        self.session = open_session(zenoh_config(listen=[self.endpoint]), "the cluster")
        self.nodes: LocalNodes | None = None
        try:
            # the workers load each run's schema files (the coordinator names them)
            self.nodes = LocalNodes(self.names, self.endpoint, wait=wait, serve=True)
            self.zids = wait_for_nodes(self.session, self.names, wait, self.nodes)
        except BaseException:
            self.close()
            raise

    def __enter__(self) -> LocalCluster:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def pids(self) -> dict[str, int]:
        return self.nodes.pids() if self.nodes is not None else {}

    def run(self, program: str, name: str | None = None, **options: Any) -> RunResult:
        """A distributed run whose nodes are this cluster's."""
        options.setdefault("schema_paths", self.schemas)
        return run_distributed(program, name, connect=[self.endpoint], **options)

    def close(self) -> None:
        if self.nodes is not None:
            for name, zid in getattr(self, "zids", {}).items():
                self.session.put(f"{JOIN}/{name}/{zid}", json.dumps({"bye": True}))
            self.nodes.stop()
            self.nodes = None
        self.session.close()
