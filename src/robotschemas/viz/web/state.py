"""What the page shows at a selected event, computed here from the trace alone.

The page's script computes the same from the same data; the browser tests compare the
two at chosen events, so this module is the written rule of what the page must show:

* **status** of a tree node (an instance or primitive place) after event ``i``:
  ``running`` while any of its activations runs; else the status of the one that ended
  last: ``ok``, ``abort``, ``killed`` (ended by a kill), ``stuck`` (still waiting when
  a stuck run stopped) or ``stopped`` (still running when the run was stopped, by
  ``--until`` or a bound); ``not-started`` before its first activation.
* **ports**: the last value that passed on each port up to event ``i``: ``nN.p`` for
  port ``p`` of the instances of node ``N`` (their reads and writes), ``in.p`` and
  ``out.q`` for the environment's writes of inputs and reads of outputs, ``via.c`` for
  transfers on connection ``c``.
* **bindings** of a node: those of its activation that ended last (the kernel records
  bindings when a process ends; a killed one keeps what it had set).

Examples
--------
>>> from ...kernel import run
>>> from ...loader import parse_text, resolve_target
>>> src = "port a, b\\nT = IN[a]<v> : OUT[b, v]"
>>> r = run(src, "T", inputs=["a=1@1"])
>>> model, term = resolve_target(parse_text(src), "T", None, results=True)
>>> nodes = plan_tree(model, term, r.trace.sites)
>>> s = state_at(r.trace.events(), nodes, 4, "ok")
>>> [(n.label, s.status[n.id]) for n in nodes if n.id in s.status], s.ports
([('T', 'running'), ('IN[a]<v>', 'ok'), ('OUT[b, v]', 'not-started')], \
{'in.a': 1, 'n2.a': 1})
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .tree import TreeNode, activations, plan_tree

__all__ = ["ViewState", "cex_event_index", "end_status", "plan_tree", "state_at"]


@dataclass(frozen=True)
class ViewState:
    """The run after event ``index``."""

    index: int
    time: float
    status: dict[int, str] = field(default_factory=dict)
    ports: dict[str, Any] = field(default_factory=dict)
    bindings: dict[int, dict[str, Any]] = field(default_factory=dict)


def end_status(status: str, cause: str, run_status: str) -> str:
    """How the page names the end of an activation."""
    if cause == "killed":
        return "killed"
    if status == "stopped":
        return "stuck" if run_status == "stuck" else "stopped"
    return status


def state_at(events: list[dict[str, Any]], nodes: list[TreeNode], index: int,
             run_status: str) -> ViewState:
    """The statuses, port values and bindings after ``events[index]``."""
    node_of, _ = activations(nodes, events[:index + 1])
    site_of: dict[int, int] = {}
    running: dict[int, int] = {}
    status: dict[int, str] = {n.id: "not-started" for n in nodes if n.site is not None}
    ports: dict[str, Any] = {}
    bindings: dict[int, dict[str, Any]] = {}
    t = 0.0
    for e in events[:index + 1]:
        kind = e["kind"]
        t = float(e["t"])
        if kind == "create":
            site_of[e["id"]] = int(e["site"])
            for nid in node_of[e["id"]]:
                running[nid] = running.get(nid, 0) + 1
                status[nid] = "running"
        elif kind == "end":
            for nid in node_of.get(e["id"], []):
                running[nid] -= 1
                bindings[nid] = dict(e.get("bindings") or {})
                if running[nid] == 0:
                    status[nid] = end_status(e["status"], e["cause"], run_status)
        elif kind in ("read", "write"):
            ids = node_of.get(e["id"], [])
            port_key = f"n{ids[0]}.{e['port']}" if ids else \
                f"s{site_of.get(e['id'])}.{e['port']}"
            ports[port_key] = e["value"]
        elif kind == "input":
            ports[f"in.{e['port']}"] = e["value"]
        elif kind == "output":
            ports[f"out.{e['port']}"] = e["value"]
        elif kind == "transfer":
            ports[f"via.{e['via']}"] = e["value"]
    return ViewState(index, t, status, ports, bindings)


def cex_event_index(labels: list[str]) -> list[int]:
    """For each step of a counterexample, the index of the last event it has made
    (-1: none yet).  Its events are its observable steps, one each, in order; ``tau``
    and ``tick`` steps make none.

    >>> cex_event_index(["a?1", "tau", "b!1", "tick", "c.2"])
    [0, 0, 1, 1, 2]
    """
    out: list[int] = []
    seen = -1
    for label in labels:
        if label not in ("tau", "tick"):
            seen += 1
        out.append(seen)
    return out
