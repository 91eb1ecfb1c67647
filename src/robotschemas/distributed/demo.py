"""``make demo``'s distributed run: the alarm clock over three OS processes.

The coordinator (this process) starts two worker nodes, ``bell`` (the ``Ring``) and
``panel`` (the ``Button``), as local processes over Zenoh on loopback, runs the plan in
virtual time, stops the workers, and shows that the run is the one a single process
makes (the same events, modulo the ``node`` field) and that it conforms.
"""

from __future__ import annotations

import os
import time
from collections import Counter
from pathlib import Path
from typing import Any

__all__ = ["show"]

PLACE = {"Ring": "bell", "Button": "panel"}


def show(console: Any, examples: str, out: str) -> None:
    from ..kernel import conforms, run
    from ..viz.timeline import draw_timeline
    from .run import run_distributed

    rs = os.path.join(examples, "robots", "alarm.rs")
    py = os.path.join(examples, "robots", "alarm.py")
    text = Path(rs).read_text(encoding="utf-8")
    began = time.perf_counter()
    one = run(text, "Alarm", schemas=py, file=rs)
    many = run_distributed(text, "Alarm", schema_paths=[py], place=PLACE, file=rs)
    took = time.perf_counter() - began
    folder = os.path.join(out, "distributed")
    os.makedirs(folder, exist_ok=True)
    svg = os.path.join(folder, "alarm.svg")
    draw_timeline(many.trace, svg)
    many.trace.save(os.path.join(folder, "alarm.json"))
    nodes = many.trace.header["nodes"]
    per_node = Counter(e["node"] for e in many.trace.events())
    same = [_strip(e) for e in many.trace.events()] == one.trace.events()
    ok = conforms(text, "Alarm", many.trace).conforms is True
    console.print("rs run examples/robots/alarm.rs Alarm --schemas examples/robots/alarm.py "
                  + " ".join(f"--place {k}={v}" for k, v in PLACE.items()))
    console.print(f"  {many.status} at t={many.time:g}, {len(many.trace.events())} events; "
                  "nodes: " + ", ".join(f"{n['name']} (pid {n['pid']}, "
                                        f"{per_node.get(n['name'], 0)} events)"
                                        for n in nodes))
    console.print(f"  the workers were started and stopped by the run; {took:.1f} s of wall "
                  "time for both runs")
    console.print(f"  the same trace as one process (modulo node names): {_yes(same)}; "
                  f"conforms: {_yes(ok)}; timeline with a lane per node: {svg}")


def _strip(e: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in e.items() if k != "node"}


def _yes(v: bool) -> str:
    return "yes" if v else "NO"
