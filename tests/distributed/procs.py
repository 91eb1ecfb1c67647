"""Processes of the command-line tests: started with a deadline, always stopped."""

from __future__ import annotations

import contextlib
import os
import select
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

RS = [sys.executable, "-m", "robotschemas.cli.main"]


@contextlib.contextmanager
def started(*args: str, cwd: Path | None = None) -> Iterator[subprocess.Popen[str]]:
    """``rs ARGS`` as a process (stdout and stderr piped, text); killed on the way out
    if it is still running."""
    p = subprocess.Popen([*RS, *args], cwd=cwd, stdin=subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        yield p
    finally:
        if p.poll() is None:
            p.kill()
        p.communicate(timeout=10)


def wait_for_line(p: subprocess.Popen[str], text: str, timeout: float) -> str:
    """Read ``p``'s stderr until it contains ``text`` (AssertionError at the deadline or
    when ``p`` ends first); what is read is returned (``communicate`` reads the rest)."""
    assert p.stderr is not None
    fd = p.stderr.fileno()
    deadline = time.monotonic() + timeout
    seen = b""
    while time.monotonic() < deadline:
        ready, _, _ = select.select([fd], [], [], 0.1)
        if not ready:
            continue
        chunk = os.read(fd, 65536)
        if not chunk:
            break  # the process closed its stderr: it ended
        seen += chunk
        if text.encode() in seen:
            return seen.decode(errors="replace")
    raise AssertionError(f"no {text!r} from the process within {timeout} s: {seen!r}")


def alive(pid: int) -> bool:
    """Whether process ``pid`` runs (a zombie, exited but not yet reaped, does not)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"
