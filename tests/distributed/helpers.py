"""Helpers of the distributed kernel's tests: plans, and runs compared event by event."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from robotschemas.kernel import RunResult

HERE = Path(__file__).resolve().parent
SCHEMAS = str(HERE / "schemas.py")
ROOT = HERE.parent.parent
ALARM_RS = ROOT / "examples" / "robots" / "alarm.rs"
ALARM_PY = ROOT / "examples" / "robots" / "alarm.py"
#: the alarm's schemas with a bell that notes its rings in the trace
ALARM_SCHEMAS = str(HERE / "alarm_schemas.py")

SPAWN = """\
port x: 0..9
port out: 0..99
schema Src[n]()(x)
schema Work[v]()(out)
Fan = IN[x]<v> :: Work[v]
Top = Src[3] # Fan
"""

RELAY = """\
port x, y: 0..9
schema Src[n]()(x)
schema Sink(y)()
schema Forever
Relay = IN[x]<v> :; OUT[y, v]
Pipe = Src[5] # (Relay, Sink)
"""


def canonical(events: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The events without their ``node`` and with instance ids numbered by first
    appearance (a distributed run in real time numbers its instances per node)."""
    names: dict[int, int] = {}

    def n(pid: Any) -> Any:
        if not isinstance(pid, int) or pid == 0:
            return pid
        return names.setdefault(pid, len(names) + 1)

    out = []
    for e in events:
        c = {k: v for k, v in e.items() if k != "node"}
        if c["kind"] == "stop":
            # why the run ended is explained from the coordinator, which sees a remote
            # instance end but not what inside it decided that: the chain starts at
            # the remote instance (docs/distributed.md); the status must agree
            c.pop("reason", None)
        for key in ("id", "parent", "by"):
            if key in c:
                c[key] = n(c[key])
        if "victims" in c:
            c["victims"] = [n(v) for v in c["victims"]]
        out.append(c)
    return out


def by_instant(events: list[dict[str, Any]]) -> dict[float, list[str]]:
    """The canonical events of each instant, in a fixed order (the order of the events
    of one instant may differ between a distributed run and one process)."""
    out: dict[float, list[str]] = {}
    for e in canonical(events):
        out.setdefault(e["t"], []).append(json.dumps(e, sort_keys=True))
    return {t: sorted(v) for t, v in out.items()}


def outcome(r: RunResult) -> tuple[Any, ...]:
    return r.status, r.time, r.outputs, r.bindings


def nodes_of(r: RunResult) -> dict[str, int]:
    """How many events each node recorded."""
    out: dict[str, int] = {}
    for e in r.trace.events():
        out[e["node"]] = out.get(e["node"], 0) + 1
    return out
