"""Local worker processes: ``rs run`` without an endpoint starts the nodes of its plan
itself, one OS process each, connected to it over TCP on 127.0.0.1, and stops them.

Each worker's output goes to a temporary file; a worker that stops early makes the
run fail with the end of that output.  :meth:`LocalNodes.stop` waits for the workers to
exit, then terminates and at last kills those that do not; it is called whatever
happens (``with LocalNodes(...)``).
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from typing import IO, Any

from ..errors import RSError

__all__ = ["LocalNodes", "node_command"]


def node_command(name: str, connect: str, *, schemas: Sequence[str] = (),
                 zenoh_config: str | None = None, wait: float = 30.0,
                 serve: bool = False) -> list[str]:
    """The command that starts node ``name`` as a worker of a local run."""
    cmd = [sys.executable, "-m", "robotschemas.cli.main", "node", name, "--connect",
           connect, "--wait-nodes", f"{wait:g}"]
    for s in schemas:
        cmd += ["--schemas", os.path.abspath(s)]
    if zenoh_config is not None:
        cmd += ["--zenoh-config", zenoh_config]
    if serve:
        cmd.append("--serve")
    return cmd


class LocalNodes:
    """The worker processes of one local run (a context manager)."""

    def __init__(self, names: Sequence[str], connect: str, *, schemas: Sequence[str] = (),
                 zenoh_config: str | None = None, wait: float = 30.0,
                 serve: bool = False) -> None:
        self.names = list(names)
        self.procs: dict[str, subprocess.Popen[bytes]] = {}
        self._logs: dict[str, IO[bytes]] = {}
        try:
            for name in self.names:
                log = tempfile.TemporaryFile()  # noqa: SIM115 (closed in stop)
                self._logs[name] = log
                self.procs[name] = subprocess.Popen(
                    node_command(name, connect, schemas=schemas, zenoh_config=zenoh_config,
                                 wait=wait, serve=serve),
                    stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)
        except OSError as e:
            self.stop()
            raise RSError(f"cannot start a worker process: {e.strerror}") from None

    def __enter__(self) -> LocalNodes:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.stop()

    def pids(self) -> dict[str, int]:
        return {n: p.pid for n, p in self.procs.items()}

    def output(self, name: str, tail: int = 2000) -> str:
        log = self._logs.get(name)
        if log is None or log.closed:
            return ""
        log.flush()
        log.seek(0)
        text = log.read().decode(errors="replace")
        return text[-tail:].strip()

    def check(self) -> None:
        """Raise an error naming a worker that has already stopped."""
        for name, p in self.procs.items():
            code = p.poll()
            if code is not None:
                out = self.output(name)
                raise RSError(f"the worker process of node {name} stopped (exit {code})"
                              + (f": {out}" if out else ""))

    def stop(self, grace: float = 3.0) -> None:
        """Wait up to ``grace`` seconds for every worker to exit, then terminate, then
        kill the rest."""
        deadline = time.monotonic() + grace
        for sig in (None, signal.SIGTERM, signal.SIGKILL):
            alive = [p for p in self.procs.values() if p.poll() is None]
            if not alive:
                break
            if sig is not None:
                for p in alive:
                    p.send_signal(sig)
                deadline = time.monotonic() + 2.0
            for p in alive:
                with contextlib.suppress(subprocess.TimeoutExpired):
                    p.wait(max(0.0, deadline - time.monotonic()))
        for log in self._logs.values():
            log.close()
