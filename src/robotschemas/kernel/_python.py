"""Python basic schemas at run time: one asyncio task per instance, and the contexts
(``ctx`` for a schema, ``env`` for an environment) through which they use the kernel.

Port operations are steps of the instance.  When the slot allows it they are taken at
once, without a task switch; otherwise the operation waits and the kernel takes it on
the instance's behalf as soon as the slot allows it (before time can advance).  A killed
instance's task is cancelled; its ports and the clock refuse it from then on.
"""

from __future__ import annotations

import asyncio
import math
import numbers
import random
import traceback
from collections import deque
from collections.abc import Iterator, Mapping, MutableMapping
from types import MappingProxyType
from typing import Any

from ..errors import RSError
from ..expressions import Value
from ._core import ABORT, EMPTY, OK, Binds, EnvironmentServices, KernelServices, Proc, Slot, Watcher
from ._leaves import pointer
from ._operators import begin_instance, instance_label
from .api import Abort

__all__ = ["EnvironmentContext", "PyProc", "SchemaContext", "rs_value"]


def rs_value(v: object) -> Value:
    """``v`` as an RS value (int, float, str, bool), or TypeError.

    >>> rs_value(True), rs_value(3), rs_value(2.5), rs_value("cup")
    (True, 3, 2.5, 'cup')
    """
    if isinstance(v, bool | str):
        return v
    if isinstance(v, numbers.Integral):
        return int(v)
    if isinstance(v, numbers.Real):
        f = float(v)
        if not math.isfinite(f):
            raise TypeError(f"RS values must be finite numbers, not {f}")
        return f
    raise TypeError(f"RS values are numbers, strings and booleans, not {type(v).__name__}")


class _Pending(Watcher):
    """A port operation waiting for its slot; the kernel completes it."""

    __slots__ = ("fut", "owner", "port", "slot", "value", "who", "write")

    def __init__(self, owner: Any, who: Proc | None, slot: Slot, port: str, write: bool,
                 value: Value | None, fut: asyncio.Future[Any]) -> None:
        self.queued = False
        self.owner = owner  # a context (schema or environment)
        self.who = who
        self.slot = slot
        self.port = port
        self.write = write
        self.value = value
        self.fut = fut
        (slot.writers if write else slot.readers).append(self)

    def step(self) -> None:
        if self.fut.done() or not self.owner.alive():
            return
        slot = self.slot
        if self.write:
            if slot.value is EMPTY:
                self.owner.put_now(slot, self.port, self.value)
                self.fut.set_result(None)
                self.detach()
        elif slot.value is not EMPTY:
            v = self.owner.take_now(slot, self.port)
            self.fut.set_result(v)
            self.detach()

    def detach(self) -> None:
        watchers = self.slot.writers if self.write else self.slot.readers
        if self in watchers:
            watchers.remove(self)


class _Base:
    """What schema and environment contexts share: clock, world, randomness, notes."""

    k: KernelServices

    def alive(self) -> bool:
        raise NotImplementedError

    def _check(self) -> None:
        if not self.alive():
            raise asyncio.CancelledError()

    @property
    def now(self) -> float:
        """The kernel's time, in time units."""
        return self.k.clock.now()

    @property
    def world(self) -> Any:
        """The run's simulated world (see :func:`robotschemas.kernel.world`)."""
        return self.k.world

    @property
    def random(self) -> random.Random:
        """The run's random generator (seeded from the run's seed)."""
        return self.k.rng

    async def sleep(self, duration: float) -> None:
        """Let ``duration`` time units pass (virtual or scaled wall time)."""
        self._check()
        clock = self.k.clock
        d = max(0.0, float(duration))
        if clock.virtual:
            now = clock.raw()
            d = max(0.0, round(now + d, 9) - now)
        await asyncio.sleep(d * clock.scale)
        self._check()

    async def sleep_until(self, t: float) -> None:
        """Wait until the kernel's time is ``t``."""
        await self.sleep(t - self.now)

    def _slot(self, port: str, ports: Mapping[str, Slot], names: tuple[str, ...],
              kind: str) -> Slot:
        if port not in names:
            have = ", ".join(names) or "none"
            raise RSError(f"{self.describe()} has no {kind} port {port!r} ({kind} ports: "
                          f"{have})")
        return ports[port]

    def describe(self) -> str:
        raise NotImplementedError

    def put_now(self, slot: Slot, port: str, v: Value | None) -> None:
        raise NotImplementedError

    def take_now(self, slot: Slot, port: str) -> Value:
        raise NotImplementedError

    async def _read(self, slot: Slot, port: str, who: Proc | None) -> Value:
        self._check()
        if slot.value is not EMPTY:
            v = self.take_now(slot, port)
            self.k.after_step()
            return v
        op = _Pending(self, who, slot, port, False, None, self.k.loop.create_future())
        try:
            v = await op.fut
        finally:
            op.detach()
        self.k.after_step()
        return v  # type: ignore[no-any-return]

    async def _write(self, slot: Slot, port: str, value: object, who: Proc | None) -> None:
        v = rs_value(value)
        self._check()
        if slot.value is EMPTY:
            self.put_now(slot, port, v)
            self.k.after_step()
            return
        op = _Pending(self, who, slot, port, True, v, self.k.loop.create_future())
        try:
            await op.fut
        finally:
            op.detach()
        self.k.after_step()


class _Results(MutableMapping[str, Value]):
    """A schema's results: only the declared names, RS values only."""

    def __init__(self, proc: PyProc) -> None:
        self._proc = proc

    def __getitem__(self, name: str) -> Value:
        return self._proc.results[name]

    def __setitem__(self, name: str, value: object) -> None:
        proc = self._proc
        if name not in proc.bp.impl.results:
            raise RSError(f"{proc.describe()} has no result {name!r} (results: "
                          f"{', '.join(proc.bp.impl.results) or 'none'})")
        if not proc.status:
            proc.results[name] = rs_value(value)

    def __delitem__(self, name: str) -> None:
        del self._proc.results[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._proc.results)

    def __len__(self) -> int:
        return len(self._proc.results)


class SchemaContext(_Base):
    """What a running basic schema sees (its ``ctx`` argument).

    Ports: ``await ctx.read(p)`` waits for a value in input slot p and takes it;
    ``ctx.poll(p)`` takes it only if there is one (else None); ``await ctx.write(q, v)``
    waits for output slot q to be empty and fills it; ``ctx.offer(q, v)`` fills it only
    if it is empty (returns whether it did).  Time: ``ctx.now``, ``await ctx.sleep(d)``,
    ``await ctx.sleep_until(t)``.  ``ctx.results`` (set results; they survive a kill),
    ``ctx.params``, ``ctx.name``, ``ctx.id``, ``ctx.instance`` (the id EXISTS would bind),
    ``ctx.world``, ``ctx.random``, ``ctx.log(message)`` (a note in the trace),
    ``ctx.abort(reason)`` (end with abort).
    """

    def __init__(self, proc: PyProc) -> None:
        self._proc = proc
        self.k = proc.cx.k
        self.results: MutableMapping[str, Value] = _Results(proc)
        self.params: Mapping[str, Value] = MappingProxyType(dict(proc.params))

    @property
    def name(self) -> str:
        return str(self._proc.bp.schema)

    @property
    def id(self) -> int:
        return self._proc.id

    @property
    def instance(self) -> str:
        return pointer(self._proc)

    def alive(self) -> bool:
        return not self._proc.status and not self.k.finished

    def describe(self) -> str:
        return f"schema {self.name} (instance {self.id})"

    def put_now(self, slot: Slot, port: str, v: Value | None) -> None:
        self.k.put(slot, v, self._proc, port)

    def take_now(self, slot: Slot, port: str) -> Value:
        v: Value = self.k.take(slot, self._proc, port)
        return v

    def _port(self, port: str, out: bool) -> Slot:
        impl = self._proc.bp.impl
        names = impl.outs if out else impl.ins
        return self._slot(port, self._proc.ports, names, "output" if out else "input")

    async def read(self, port: str) -> Value:
        """Wait for a value on input ``port`` and take it."""
        return await self._read(self._port(port, False), port, self._proc)

    async def write(self, port: str, value: object) -> None:
        """Wait until output ``port`` is empty and put ``value`` in it."""
        await self._write(self._port(port, True), port, value, self._proc)

    def poll(self, port: str) -> Value | None:
        """Take the value on input ``port`` if there is one (None otherwise)."""
        slot = self._port(port, False)
        self._check()
        if slot.value is EMPTY:
            return None
        v = self.take_now(slot, port)
        self.k.after_step()
        return v

    def offer(self, port: str, value: object) -> bool:
        """Put ``value`` in output ``port`` if it is empty; whether it did."""
        slot = self._port(port, True)
        v = rs_value(value)
        self._check()
        if slot.value is not EMPTY:
            return False
        self.put_now(slot, port, v)
        self.k.after_step()
        return True

    def log(self, message: str) -> None:
        """Record a note in the run's trace."""
        self.k.record_note(self._proc, str(message))

    def abort(self, reason: str = "") -> None:
        """End the instance with abort (raises :class:`Abort`)."""
        raise Abort(reason)


class EnvironmentContext(_Base):
    """What a Python environment sees (its ``env`` argument): ``await env.write(p, v)``
    puts a value in top-level input p (waiting until it is empty), ``await
    env.read(q)`` returns the next value the run's environment read from top-level
    output q, ``env.outputs`` lists every ``(port, value, time)`` read so far; plus
    ``now``, ``sleep``, ``sleep_until``, ``world``, ``random`` and ``log``."""

    k: EnvironmentServices

    def __init__(self, k: EnvironmentServices, name: str) -> None:
        self.k = k
        self.name = name
        self._queues: dict[str, deque[Value]] = {p: deque() for p in k.plan.outs}
        self._waiting: dict[str, list[asyncio.Future[Value]]] = {}

    def alive(self) -> bool:
        return not self.k.finished

    def describe(self) -> str:
        return f"the environment {self.name}"

    @property
    def outputs(self) -> list[tuple[str, Value, float]]:
        return list(self.k.outputs)

    def put_now(self, slot: Slot, port: str, v: Value | None) -> None:
        assert v is not None
        self.k.env_input(slot, port, v)

    def take_now(self, slot: Slot, port: str) -> Value:
        raise RSError("the environment reads outputs through env.read")

    async def write(self, port: str, value: object) -> None:
        """Wait until top-level input ``port`` is empty and put ``value`` in it."""
        slot = self._slot(port, self.k.top, self.k.plan.ins, "input")
        await self._write(slot, port, value, None)

    async def read(self, port: str) -> Value:
        """The next value read from top-level output ``port``."""
        self._slot(port, self.k.top, self.k.plan.outs, "output")
        self._check()
        queue = self._queues[port]
        if queue:
            return queue.popleft()
        fut: asyncio.Future[Value] = self.k.loop.create_future()
        self._waiting.setdefault(port, []).append(fut)
        return await fut

    def delivered(self, port: str, v: Value) -> None:
        """The run's environment has read ``v`` from output ``port``."""
        for fut in self._waiting.pop(port, []):
            if not fut.done():
                fut.set_result(v)
                return
        self._queues[port].append(v)

    def log(self, message: str) -> None:
        self.k.record_note(None, str(message))


class PyProc(Proc):
    """An instance of a Python basic schema: one asyncio task."""

    __slots__ = ("ctx", "params", "results", "said", "task")

    def start(self) -> None:
        bp = self.bp
        k = self.cx.k
        self.task: asyncio.Task[None] | None = None
        self.said = ""  # why it ended, in its own words (``Abort``, an exception)
        self.results: dict[str, Value] = {}
        self.params: dict[str, Value] = {}
        params = begin_instance(self)
        if params is None:
            return
        self.params = params
        self.ctx = SchemaContext(self)
        self.task = k.spawn_task(self._main(), f"{bp.schema}#{self.id}",
                                 f"{instance_label(bp.schema, params)} (schema "
                                 f"{bp.schema}, instance {self.id})")

    async def _main(self) -> None:
        k = self.cx.k
        impl = self.bp.impl
        try:
            ret = await impl.fn(self.ctx, **self.params)
        except Abort as e:
            if e.args and e.args[0]:
                self.said = str(e.args[0])
                k.record_note(self, f"abort: {e.args[0]}")
            self._finish(ABORT, "abort")
        except asyncio.CancelledError:
            task = asyncio.current_task()
            if self.status or k.finished or (task is not None and task.cancelling()):
                raise  # killed by its context, or the run is over
            # nobody cancelled it: the schema raised CancelledError itself
            self._fail("CancelledError: raised by the schema itself (nothing cancelled it)")
        except KeyboardInterrupt:
            raise  # Ctrl-C stops the whole run (``Kernel.run``)
        except BaseException as e:
            self._fail(f"{type(e).__name__}: {e}")
        else:
            if isinstance(ret, Mapping) and not self.status:
                try:
                    for name, v in ret.items():
                        self.ctx.results[name] = v
                except (RSError, TypeError) as e:
                    k.record_error(self, f"{type(e).__name__}: {e}", traceback.format_exc())
                    self._finish(ABORT, "error")
                    return
            self._finish(OK, "self")

    def _fail(self, message: str) -> None:
        """The schema failed: record the error with its traceback; abort the SI."""
        if not self.status:
            self.said = message
            self.cx.k.record_error(self, message, traceback.format_exc())
            self._finish(ABORT, "error")

    def _finish(self, status: int, cause: str) -> None:
        if self.status or self.cx.k.finished:
            return
        self.end(status, self._binds(), cause)
        self.cx.k.after_step()

    def _binds(self) -> Binds:
        return {local: self.results[d] for d, local in self.bp.result_map
                if d in self.results}

    def current_binds(self) -> Binds:
        return self._binds()

    def kill(self, cause: str = "killed") -> None:
        if self.status:
            return
        Proc.kill(self, cause)
        task = self.task
        if task is not None and not task.done():
            task.cancel()

    def release(self) -> None:
        self.cx.xs.remove(self.bp.schema, self)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        ops = [w for p in self.ports.values() for w in (*p.readers, *p.writers)
               if isinstance(w, _Pending) and w.who is self]
        for op in ops:
            what = f"room on port {op.port}" if op.write else f"a value on port {op.port}"
            out.append((self, what))
        if not ops:
            out.append((self, "something outside the kernel (no port, no timer)"))
