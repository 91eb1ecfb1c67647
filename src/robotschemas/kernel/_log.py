"""``rs run --log``: every event of a run as a line of text, printed as it happens.

The kernel records each event with one ``extend`` of its flat record (``_trace``), so
the log replaces that record with a list that also prints what it is given.  A line
gives the kernel time, the wall-clock seconds since the run started, and the event in
words, with instances named by their labels::

    t=1.5      0.004 s  Locate["ball"] (#2) ends abort (abort)

Lines go out at once in real time; in virtual time they are flushed at least every
tenth of a second, so a run that hangs still shows how far it got.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from typing import Any, TextIO

from ..expressions import format_value
from ._trace import label_of

__all__ = ["EventLog", "Observers", "event_text"]


class _Logged(list[Any]):
    """The kernel's flat event record, printing every event appended to it."""

    def __init__(self, items: Iterable[Any], log: EventLog) -> None:
        super().__init__(items)
        self.log = log

    def extend(self, event: Iterable[Any]) -> None:
        event = tuple(event)
        super().extend(event)
        self.log.emit(event)


class EventLog:
    """An observer of a run (``start(kernel)`` before, ``stop()`` after) that writes
    each event to ``out`` as it is recorded."""

    def __init__(self, out: TextIO, flush_every: float = 0.1) -> None:
        self.out = out
        self.flush_every = flush_every
        self.labels: dict[int, str] = {}
        self._t0 = self._flushed = 0.0
        self._realtime = False

    def start(self, k: Any) -> None:
        self._t0 = self._flushed = time.perf_counter()
        self._realtime = bool(k.realtime)
        k.trace = _Logged(k.trace, self)

    def stop(self) -> None:
        self.out.flush()

    def emit(self, event: tuple[Any, ...]) -> None:
        now = time.perf_counter()
        if event[0] == "create":
            self.labels[event[2]] = label_of(event)
        self.out.write(f"t={event[1]:<8g} {now - self._t0:8.3f} s  "
                       f"{event_text(event, self.labels)}\n")
        if self._realtime or now - self._flushed >= self.flush_every:
            self.out.flush()
            self._flushed = now


def event_text(ev: tuple[Any, ...], labels: dict[int, str]) -> str:
    """One recorded event in words (``labels``: instance id -> label).

    >>> event_text(("create", 0.0, 2, "Grasp", "Grasp[1]", 1, 0, {"i": 1}), {})
    'Grasp[1] (#2) starts (in #1)'
    >>> event_text(("write", 1.0, 2, "x", 3), {2: "Grasp[1]"})
    'Grasp[1] (#2) writes x=3'
    >>> event_text(("stop", 2.0, "ok", ""), {})
    'the run stops: ok'
    """
    kind = ev[0]

    def who(pid: Any) -> str:
        if not pid:
            return "the environment"
        return f"{labels.get(pid, 'instance')} (#{pid})"

    if kind == "create":
        parent = f" (in #{ev[5]})" if ev[5] is not None else ""
        return f"{labels.get(ev[2], label_of(ev))} (#{ev[2]}) starts{parent}"
    if kind == "end":
        return f"{who(ev[2])} ends {ev[3]} ({ev[4]})"
    if kind in ("read", "write"):
        return f"{who(ev[2])} {kind}s {ev[3]}={format_value(ev[4])}"
    if kind == "transfer":
        hidden = "" if ev[4] else " (hidden)"
        return f"transfer {ev[2]}.{format_value(ev[3])}{hidden}"
    if kind == "input":
        return f"the environment writes {ev[2]}={format_value(ev[3])}"
    if kind == "output":
        return f"the environment reads {ev[2]}={format_value(ev[3])}"
    if kind == "kill":
        where = f" in #{ev[2]}" if ev[2] is not None else ""
        return f"'{ev[3]}'{where} kills what still runs in it"
    if kind == "error":
        return f"error in {who(ev[2])}: {str(ev[3]).splitlines()[0] if ev[3] else ''}"
    if kind == "note":
        return f"note from {who(ev[2])}: {ev[3]}"
    if kind == "stop":
        return f"the run stops: {ev[2]}" + (f" ({ev[3]})" if ev[3] else "")
    return str(ev)


class Observers:
    """Several observers of one run, started in order and stopped in reverse."""

    def __init__(self, *observers: Any) -> None:
        self.observers = [o for o in observers if o is not None]

    def start(self, k: Any) -> None:
        for o in self.observers:
            o.start(k)

    def stop(self) -> None:
        for o in reversed(self.observers):
            o.stop()
