"""One trace from the events of every node.

In virtual time the coordinator's own record is its flat event list, and the events of
the workers came in blocks with the messages that passed the thread of control back to
it (``NodeKernel.splices``): each block goes where it came, so the events are in the
order they happened.  In real time the blocks came every few milliseconds, and the
events are merged by time (stably: the coordinator's first at equal times).

A ``kill`` event that left its node while the kill was still going on carries a
reference, and a ``_patch`` event later gives its complete list of victims.

Examples
--------
>>> flat = ["input", 0.0, "a", 1, "stop", 1.0, "ok", ""]
>>> block = [{"kind": "read", "t": 0.0, "id": 2, "port": "a", "value": 1, "node": "arm"}]
>>> [e["node"] for e in assemble(flat, [(4, block)], [], "main", by_time=False)]
['main', 'arm', 'main']
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..kernel._trace import WIDTH, event_dict, unflatten

__all__ = ["assemble"]


def assemble(flat: list[Any], splices: Sequence[tuple[int, list[dict[str, Any]]]],
             late: Sequence[dict[str, Any]], node: str, *, by_time: bool
             ) -> list[dict[str, Any]]:
    """The run's events: the coordinator's ``flat`` record (its node is ``node``) with
    the workers' ``splices`` (position in ``flat``, events), and the ``late`` events
    (sent after the run was over) before the final ``stop``."""
    out: list[dict[str, Any]] = []
    cuts = sorted(range(len(splices)), key=lambda i: splices[i][0])
    ci = 0
    pos = 0
    for raw in unflatten(flat):
        while ci < len(cuts) and splices[cuts[ci]][0] <= pos:
            out.extend(splices[cuts[ci]][1])
            ci += 1
        if raw[0] == "stop":
            out.extend(late)
            late = ()
        e = event_dict(raw)
        e["node"] = node
        out.append(e)
        pos += WIDTH[raw[0]]
    while ci < len(cuts):
        out.extend(splices[cuts[ci]][1])
        ci += 1
    out.extend(late)
    out = _patched(out)
    if by_time:
        stop = out.pop() if out and out[-1]["kind"] == "stop" else None
        out.sort(key=lambda e: e["t"])
        if stop is not None:
            out.append(stop)
    return out


def _patched(events: list[dict[str, Any]]) -> list[dict[str, Any]]:
    refs = {e["_ref"]: e for e in events if "_ref" in e}
    out = []
    for e in events:
        if e["kind"] == "_patch":
            target = refs.get(e["ref"])
            if target is not None:
                target["victims"] = list(e["victims"])
            continue
        e.pop("_ref", None)
        out.append(e)
    return out
