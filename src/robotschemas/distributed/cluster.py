"""A set of local worker nodes that serve run after run (for tests, benchmarks and
the demo): starting Python worker processes once saves seconds per run.

``with LocalCluster(["w1", "w2"]) as c: c.run(text, "Plan", place={...})`` starts the
workers (``rs node NAME --connect ENDPOINT --serve``) around a Zenoh session that
listens on a free loopback port; each :meth:`LocalCluster.run` is a coordinator that
connects there.  Closing says bye to the workers and stops their processes.
"""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from collections.abc import Sequence
from typing import Any

from ..kernel.run import RunResult
from .join import JOIN, wait_for_nodes
from .launch import LocalNodes
from .run import run_distributed
from .transport import free_endpoint, open_session, zenoh_config

__all__ = ["KillAfter", "LocalCluster"]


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


class KillAfter:
    """An observer of a run (``run_distributed(..., observer=...)``) that SIGKILLs
    process ``pid`` ``delay`` seconds after the run starts: a node lost mid-run.  It
    keeps the coordinator's kernel, whose clock maps the trace's times to
    ``time.monotonic`` (``k.clock.to_loop(t)``), and the instant of the kill."""

    def __init__(self, pid: int, delay: float) -> None:
        self.pid, self.delay = pid, delay
        self.k: Any = None
        self.killed: list[float] = []

    def start(self, k: Any) -> None:
        self.k = k
        threading.Thread(target=self._kill, daemon=True).start()

    def _kill(self) -> None:
        time.sleep(self.delay)
        self.killed.append(time.monotonic())
        os.kill(self.pid, signal.SIGKILL)

    def stop(self) -> None:
        pass

    def seen_after(self, t: float) -> float:
        """Seconds from the kill to the trace time ``t`` of the run (real time)."""
        return float(self.k.clock.to_loop(t) - self.killed[0])
