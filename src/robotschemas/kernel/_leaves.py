"""The primitives as kernel processes.

``NULL``/``STOP`` end ok at once and ``ABORT`` abort at once; ``INF`` never ends;
``IN[p]<v>`` takes the value of slot p in one step; ``OUT[p, e]`` evaluates e when
created and fills the empty slot p in one step; ``DELAY[t]`` ends at the ``ceil(t)``-th
tick after its creation (``t <= 0``: at once); ``RAN`` ends after a random whole number
of ticks from the run's seeded generator (possibly none: then after one step);
``EXISTS[s]<si>`` ends as soon as an SI of schema s is alive in its scope (the innermost
enclosing assemblage, or the top level), binding ``si`` to that instance's id.
"""

from __future__ import annotations

import math

from ..errors import RSRuntimeError
from ..expressions import format_value
from ._core import ABORT, EMPTY, OK, Proc, Slot

__all__ = ["AbortProc", "DelayProc", "ExistsProc", "InProc", "InfProc", "NullProc",
           "OutProc", "RanProc", "pointer"]


def pointer(p: Proc) -> str:
    """The value EXISTS binds for instance ``p``: ``"Name#id"``."""
    return f"{getattr(p.bp, 'schema', '?')}#{p.id}"


class NullProc(Proc):
    __slots__ = ()

    def start(self) -> None:
        self.cx.k.record_create(self, self.bp.name, self.bp.text, self.bp.site)
        self.end(OK, {})


class AbortProc(Proc):
    __slots__ = ()

    def start(self) -> None:
        self.cx.k.record_create(self, "ABORT", "ABORT", self.bp.site)
        self.end(ABORT, {})


class InfProc(Proc):
    __slots__ = ()

    def start(self) -> None:
        self.cx.k.record_create(self, "INF", "INF", self.bp.site)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        out.append((self, "nothing: INF runs until it is killed"))


class InProc(Proc):
    __slots__ = ("slot",)

    def start(self) -> None:
        k = self.cx.k
        bp = self.bp
        k.record_create(self, "IN", bp.text, bp.site)
        slot = self.ports[bp.port]
        self.slot = slot
        slot.readers.append(self)
        if slot.value is not EMPTY:
            k.poke(self)

    def step(self) -> None:
        if self.status:
            return
        slot = self.slot
        if slot.value is EMPTY:
            return
        v = self.cx.k.take(slot, self, self.bp.port)
        var = self.bp.var
        self.end(OK, {var: v} if var else {})

    def release(self) -> None:
        self.slot.readers.remove(self)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        out.append((self, f"a value on port {_port(self.bp.port, self.slot)}"))


class OutProc(Proc):
    __slots__ = ("slot", "value")

    def start(self) -> None:
        k = self.cx.k
        bp = self.bp
        slot = self.ports[bp.port]
        self.slot = slot
        try:
            v = bp.fn(self.env)
        except RSRuntimeError as e:
            k.record_create(self, "OUT", bp.text, bp.site)
            k.record_error(self, e.message)
            self.end(ABORT, {}, "error")
            return
        self.value = v
        k.record_create(self, "OUT", bp, bp.site, v)  # label made from (bp, v) when read
        slot.writers.append(self)
        if slot.value is EMPTY:
            k.poke(self)

    def step(self) -> None:
        if self.status or self.slot.value is not EMPTY:
            return
        self.cx.k.put(self.slot, self.value, self, self.bp.port)
        self.end(OK, {})

    def release(self) -> None:
        writers = self.slot.writers
        if self in writers:
            writers.remove(self)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        out.append((self, f"room on port {_port(self.bp.port, self.slot)} (it holds "
                          f"{format_value(self.slot.value)})"))


class DelayProc(Proc):
    __slots__ = ("due",)

    def start(self) -> None:
        k = self.cx.k
        bp = self.bp
        self.due = 0
        try:
            t = bp.fn(self.env)
        except RSRuntimeError as e:
            k.record_create(self, "DELAY", bp.text, bp.site)
            k.record_error(self, e.message)
            self.end(ABORT, {}, "error")
            return
        k.record_create(self, "DELAY", f"DELAY[{format_value(t)}]", bp.site)
        if isinstance(t, bool) or not isinstance(t, int | float):
            k.record_error(self, f"DELAY needs a number, got {format_value(t)}")
            self.end(ABORT, {}, "error")
            return
        if t <= 0:
            self.end(OK, {})
            return
        self.due = k.clock.last_tick + math.ceil(t)
        k.clock.at_tick(self.due, self)

    def on_tick(self, k: int) -> None:
        if not self.status:
            self.end(OK, {})

    def release(self) -> None:
        if self.due:
            self.cx.k.clock.cancel_tick(self.due, self)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        out.append((self, f"tick {self.due}"))


class RanProc(Proc):
    __slots__ = ("due", "ready")

    def start(self) -> None:
        k = self.cx.k
        k.record_create(self, "RAN", "RAN", self.bp.site)
        n = k.ran_ticks()
        self.due = 0
        self.ready = n == 0
        if self.ready:
            k.poke(self)
        else:
            self.due = k.clock.last_tick + n
            k.clock.at_tick(self.due, self)

    def on_tick(self, k: int) -> None:
        self.ready = True
        self.cx.k.poke(self)  # ends by a step of its own, after the tick

    def step(self) -> None:
        if self.ready and not self.status:
            self.cx.k.steps += 1
            self.end(OK, {})

    def release(self) -> None:
        if self.due and not self.ready:
            self.cx.k.clock.cancel_tick(self.due, self)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        out.append((self, f"tick {self.due}"))


class ExistsProc(Proc):
    __slots__ = ("target",)

    def start(self) -> None:
        k = self.cx.k
        bp = self.bp
        name = self.env.get(bp.target.name, bp.target.name)
        self.target = format_value(name) if not isinstance(name, str) else name
        k.record_create(self, bp.name, f"{bp.name}[{self.target}]", bp.site)
        xs = self.cx.xs
        xs.waiters.setdefault(self.target, []).append(self)
        if xs.first(self.target) is not None:
            k.poke(self)

    def step(self) -> None:
        if self.status:
            return
        found = self.cx.xs.first(self.target)
        if found is None:
            return
        self.cx.k.steps += 1
        var = self.bp.var
        self.end(OK, {var: pointer(found)} if var else {})

    def release(self) -> None:
        waiters = self.cx.xs.waiters.get(self.target)
        if waiters is not None and self in waiters:
            waiters.remove(self)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        out.append((self, f"an instance of {self.target} in its scope"))


def _port(name: str, slot: Slot) -> str:
    return name if slot.name == name else f"{name} (slot {slot.name})"
