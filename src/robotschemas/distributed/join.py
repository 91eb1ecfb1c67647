"""Joining a run: nodes announce themselves, the coordinator says hello, each node
checks that it runs the same program with the same schemas and answers.

* A node waiting for a run holds the liveliness token ``rs/nodes/<name>/<zid>`` and
  listens on ``rs/join/<name>/<zid>``.
* The coordinator waits (``--wait-nodes``) until every node its plan needs is there,
  once; two nodes with one name are an error.  It sends each a *hello*: the run's id,
  the program text, the target, the placement and the run's options.
* The node compares the program it was given (``rs node --program``) and its schema
  files (by SHA-256, file by file) with the coordinator's, compiles the plan, opens the
  run's inbox and waits until it sees every other node of the run; then it answers
  ``joined``, or ``joined`` with the reason it refuses.

Examples
--------
>>> refusal_of([["a.py", "11"]], [["a.py", "22"]])
"its schemas differ from the coordinator's: a.py has SHA-256 11… here and 22… there"
"""

from __future__ import annotations

import hashlib
import json
import queue
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from ..errors import RSError
from .transport import Message, Transport

__all__ = ["JOIN", "digests", "refusal_of", "send_hellos", "wait_for_nodes",
           "wait_for_peers"]

JOIN = "rs/join"
PRESENCE = "rs/nodes"


def digests(paths: Iterable[str]) -> list[list[str]]:
    """``[file name, SHA-256]`` of each schema file, sorted."""
    out = []
    for p in paths:
        try:
            data = Path(p).read_bytes()
        except OSError as e:
            raise RSError(f"cannot read {p}: {e.strerror}") from None
        out.append([Path(p).name, hashlib.sha256(data).hexdigest()])
    return sorted(out)


def refusal_of(mine: Sequence[Sequence[str]], theirs: Sequence[Sequence[str]]) -> str | None:
    """Why a node with schema files ``mine`` cannot join a coordinator with ``theirs``
    (None: they are the same)."""
    if [list(x) for x in mine] == [list(x) for x in theirs]:
        return None
    a = {n: h for n, h in mine}
    b = {n: h for n, h in theirs}
    parts = []
    for name in sorted(set(a) | set(b)):
        if name not in a:
            parts.append(f"{name} is missing here")
        elif name not in b:
            parts.append(f"{name} is not the coordinator's")
        elif a[name] != b[name]:
            parts.append(f"{name} has SHA-256 {a[name][:12]}… here and {b[name][:12]}… "
                         "there")
    return "its schemas differ from the coordinator's: " + "; ".join(parts)


def wait_for_nodes(session: Any, names: Sequence[str], wait: float,
                   procs: Any = None) -> dict[str, str]:
    """Wait up to ``wait`` seconds until every node in ``names`` is announced; their
    Zenoh ids by name.  ``procs`` (local workers) are checked for an early exit."""
    found: queue.SimpleQueue[tuple[str, str, bool]] = queue.SimpleQueue()

    def seen(sample: Any) -> None:
        _, _, name, zid = str(sample.key_expr).split("/")
        found.put((name, zid, str(sample.kind).endswith("PUT")))

    sub = session.liveliness().declare_subscriber(f"{PRESENCE}/*/*", seen, history=True)
    present: dict[str, set[str]] = {}
    deadline = time.monotonic() + wait
    try:
        while True:
            if all(present.get(n) for n in names):
                dup = [n for n in names if len(present[n]) > 1]
                if dup:
                    raise RSError(f"two nodes are called '{dup[0]}' (Zenoh ids "
                                  f"{', '.join(sorted(present[dup[0]]))}); give each node "
                                  "its own name")
                return {n: next(iter(present[n])) for n in names}
            if procs is not None:
                procs.check()
            left = deadline - time.monotonic()
            if left <= 0:
                missing = [n for n in names if not present.get(n)]
                raise RSError(f"the node{'s' if len(missing) > 1 else ''} "
                              f"{', '.join(missing)} did not join within {wait:g} s "
                              "(start them with: rs node NODE --connect ENDPOINT)")
            try:
                name, zid, put = found.get(timeout=min(left, 0.1))
            except queue.Empty:
                continue
            if put:
                present.setdefault(name, set()).add(zid)
            else:
                present.get(name, set()).discard(zid)
    finally:
        sub.undeclare()


def send_hellos(session: Any, net: Transport, zids: dict[str, str], hello: dict[str, Any],
                wait: float, procs: Any = None) -> dict[str, dict[str, Any]]:
    """Say hello to every node (again every tenth of a second until it answers) and wait up
    to ``wait`` seconds for the answers; each node's answer by name."""
    data = json.dumps(hello).encode()
    answers: dict[str, dict[str, Any]] = {}
    deadline = time.monotonic() + wait
    last = 0.0
    while len(answers) < len(zids):
        now = time.monotonic()
        if now - last >= 0.1:
            for name, zid in zids.items():
                if name not in answers:
                    session.put(f"{JOIN}/{name}/{zid}", data)
            last = now
        if procs is not None:
            procs.check()
        left = deadline - now
        if left <= 0:
            missing = sorted(set(zids) - set(answers))
            raise RSError(f"the node{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
                          f"did not answer within {wait:g} s")
        try:
            msg: Message = net.inbox.get(timeout=min(left, 0.1))
        except queue.Empty:
            continue
        net.note_liveliness(msg)
        if msg[0] == "joined" and msg[2] in zids:
            answers[msg[2]] = msg[3]
    return answers


def wait_for_peers(net: Transport, names: Iterable[str], wait: float) -> None:
    """Wait until the liveliness tokens of the nodes ``names`` are seen (their inboxes
    are open)."""
    want = set(names) - {net.name}
    deadline = time.monotonic() + wait
    while not want <= net.alive:
        left = deadline - time.monotonic()
        if left <= 0:
            raise RSError(f"cannot see the node{'s' if len(want) > 1 else ''} "
                          f"{', '.join(sorted(want - net.alive))} of the run")
        try:
            msg = net.inbox.get(timeout=min(left, 0.1))
        except queue.Empty:
            continue
        net.note_liveliness(msg)
