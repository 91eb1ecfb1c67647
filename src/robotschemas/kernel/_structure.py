"""What ``rs conform`` checks of a run beyond its labels: the structure of the trace.

The walk along the LTS (``conform.py``) checks the observable labels, but creations,
ends and kills take no step there, and what a Python schema writes inside the plan is
``tau``.  :func:`structure_problem` checks the rest of what does not depend on the
schemas' code, event by event:

* times never go back, and the run's ``stop`` is its last event;
* every instance is created once, by a parent that is alive then (or at the top
  level), as a schema, definition, automaton or primitive of the program;
* every event of an instance (read, write, note, error, end) comes after its creation
  and before its end (if it has one: an instance whose place a tail call took may
  end before its parts, or have no end event of its own);
* a ``kill`` ends its victims, alive until then, at its own time, with cause
  ``killed``;
* in virtual time, a ``DELAY[t]`` that ends by itself does so at the ``ceil(t)``-th
  time-unit boundary after its creation (created at 1.5, ``DELAY[1]`` ends at 2);
* every value a Python schema writes lies in its port's domain (the semantics lets an
  abstract schema write nothing else; ``{0, 1}`` for a port declared without one).

What is taken on trust is what only the schemas' code decides: when a Python schema
reads, writes, logs and ends, and which values (in the domain) it writes.  A trace
edited by hand fails one of these checks or the walk, unless the edit is one a Python
schema could have made itself.
"""

from __future__ import annotations

import math
import re
from typing import Any

from ..expressions import Value, format_value
from ..syntax import ast as A
from ..syntax.model import Model

__all__ = ["structure_problem", "trusted_parts"]

DELAY_LABEL = re.compile(r"^DELAY\[(-?[0-9.eE+]+)\]$")


def structure_problem(events: list[dict[str, Any]], header: dict[str, Any], model: Model
                      ) -> tuple[int, str] | None:
    """The first event (its index) that breaks the structure the plan allows, with why;
    None when the trace has none."""
    python = {n for n, s in model.schemas.items() if s.kind == "basic"}
    known = set(model.schemas) | set(A.PRIMITIVES)
    created: dict[int, dict[str, Any]] = {}
    alive: set[int] = set()
    ended: set[int] = set()
    pending: list[tuple[int, float, set[int]]] = []  # kills: (event, time, victims left)
    last = -math.inf
    # in real time a kill and its victims' ends are stamped by the clock as they happen
    # (on several nodes, a message apart): "at once" is then within the time unit
    realtime = header.get("clock") == "realtime"
    for i, e in enumerate(events):
        kind, t = e["kind"], float(e["t"])
        if t < last - 1e-9:
            return i, f"time goes back from t={last:g} to t={t:g}"
        last = t
        if pending and (math.floor(t) > math.floor(pending[0][1]) if realtime
                        else pending[0][1] < t - 1e-9):
            _, when, left = pending[0]
            return i, (f"the kill at t={when:g} did not end {_ids(left)} at once")
        pid: int = e.get("id") or 0
        if kind == "create":
            if pid in created:
                return i, f"instance {pid} is created twice"
            if e["name"] not in known:
                return i, f"{e['label']} is no schema or primitive of the program"
            parent = e.get("parent")
            if parent is not None and parent not in alive:
                return i, (f"{e['label']} (#{pid}) is created in instance {parent}, which "
                           f"{'has ended' if parent in ended else 'was never created'}")
            created[pid] = e
            alive.add(pid)
            continue
        if kind in ("read", "write", "note", "error", "end") and pid:
            if pid not in created:
                return i, f"{_an(kind)} of instance {pid}, which was never created"
            if pid in ended:
                return i, f"{_an(kind)} of {_who(created[pid])} after its end"
        if kind == "write" and pid in created and created[pid]["name"] in python:
            domain = model.domain(e["port"])
            if e["value"] not in domain:
                return i, (f"{_who(created[pid])} wrote {format_value(e['value'])} to port "
                           f"{e['port']}, outside its domain {_domain(domain)}")
        if kind == "end":
            problem = _end_problem(e, created[pid], header.get("clock") == "virtual")
            if problem:
                return i, problem
            alive.discard(pid)
            ended.add(pid)
            for k in pending:
                if pid in k[2]:
                    if e["cause"] != "killed":
                        return i, (f"{_who(created[pid])} ends by cause {e['cause']}, "
                                   f"but the kill at t={k[1]:g} ended it")
                    k[2].discard(pid)
            pending = [k for k in pending if k[2]]
        elif kind == "kill":
            victims = set(e.get("victims") or [])
            gone = victims - alive
            if gone:
                return i, f"the kill at t={t:g} ends {_ids(gone)}, not alive then"
            if victims:
                pending.append((i, t, victims))
        elif kind == "stop":
            if i != len(events) - 1:
                return i, "the run's stop is not its last event"
            if pending:
                return i, f"the kill at t={pending[0][1]:g} did not end {_ids(pending[0][2])}"
    return None


def _end_problem(e: dict[str, Any], made: dict[str, Any], virtual: bool) -> str:
    """What is wrong with the end ``e`` of the instance created by ``made`` (or '')."""
    if e["status"] not in ("ok", "abort", "stopped"):
        return f"{_who(made)} ends with the unknown status {e['status']!r}"
    match = DELAY_LABEL.match(str(made["label"]))
    if virtual and made["name"] == "DELAY" and match and e["cause"] == "self":
        try:  # ticks are the whole-number times; DELAY[t <= 0] ends at once
            n = math.ceil(float(match.group(1)))
            due = float(made["t"]) if n <= 0 else math.floor(float(made["t"]) + 1e-9) + n
        except ValueError:
            return ""
        if abs(float(e["t"]) - due) > 1e-6:
            return (f"{made['label']} (#{e['id']}) created at t={made['t']:g} ends by "
                    f"itself at t={e['t']:g}, not at t={due:g} (tick {n} after its creation)")
    return ""


def trusted_parts(events: list[dict[str, Any]], model: Model) -> list[str]:
    """The Python schemas of the run whose insides the check takes on trust."""
    python = {n for n, s in model.schemas.items() if s.kind == "basic"}
    return sorted({e["name"] for e in events if e["kind"] == "create" and e["name"] in python})


def _an(kind: str) -> str:
    return f"{'an' if kind[0] in 'aeiou' else 'a'} {kind}"


def _who(made: dict[str, Any]) -> str:
    return f"{made['label']} (#{made['id']})"


def _ids(ids: set[int]) -> str:
    return ", ".join(f"#{i}" for i in sorted(ids))


def _domain(domain: tuple[Value, ...]) -> str:
    shown = ", ".join(format_value(v) for v in domain[:8])
    return "{" + shown + (", ..." if len(domain) > 8 else "") + "}"
