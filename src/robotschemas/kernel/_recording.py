"""Recording a run: the kernel's flat event record (``_trace``), mixed into the kernel.

Every event is appended as its kind, its time and its fields, one after another in one
list (``_trace.WIDTH`` gives each kind's size); the trace turns them into dicts only
when read.  Only instances and primitives get ids; operators appear through ``kill``
events.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

from ._core import STATUS_TEXT, Proc
from ._trace import CREATE, END, ERROR, KILL, MIN_WIDTH, NOTE, count_events

__all__ = ["Recording"]


class Recording:
    """The recording half of the kernel (see the module doc)."""

    trace: list[Any]
    next_id: int
    errors: list[tuple[int, str]]
    max_events: int | None
    finished: bool
    _counted: tuple[int, int]
    _victims: list[list[int]]

    if TYPE_CHECKING:  # provided by the kernel or another of its parts
        def now(self) -> float:
            ...

        def _finish_run(self, status: str, reason: str = "") -> None:
            ...

    def record_create(self, proc: Proc, name: str, label: Any, site: int,
                      args: Any = None) -> None:
        """Give ``proc`` its id and record its creation.  ``args`` is kept as given (the
        callers pass a fresh dict, or None).  An ``OUT`` passes its blueprint as the
        label and its value as ``args``: its label is made when the trace is read
        (``_trace.label_of``)."""
        self.next_id += 1
        proc.id = self.next_id
        self.trace.extend((CREATE, self.now(), proc.id, name, label, proc.cx.owner, site,
                           None if args == {} else args))

    def record_end_id(self, pid: int, status: int, cause: str, binds: Any) -> None:
        """Record the end of the process with id ``pid`` (an instance that handed its
        place over to a tail call exists only as that id)."""
        text = "stopped" if cause == "stopped" else STATUS_TEXT[status]
        self.trace.extend((END, self.now(), pid, text, cause, binds))
        if cause == "killed" and self._victims:
            self._victims[-1].append(pid)

    @contextmanager
    def killing(self, proc: Proc, op: str) -> Iterator[None]:
        victims: list[int] = []
        self.trace.extend((KILL, self.now(), proc.cx.owner, op, victims))
        self._victims.append(victims)
        try:
            yield
        finally:
            self._victims.pop()

    def record_error(self, proc: Proc | None, message: str, tb: str | None = None) -> None:
        """An error of ``proc`` (an operator's belongs to its enclosing instance; 0 is
        the run's environment, or the top level)."""
        pid = (proc.id or proc.cx.owner or 0) if proc is not None else 0
        self.errors.append((pid, message))
        self.trace.extend((ERROR, self.now(), pid, message, tb))

    def record_note(self, proc: Proc | None, message: str) -> None:
        self.trace.extend((NOTE, self.now(), proc.id if proc is not None else 0, message))

    def _check_events(self) -> None:
        assert self.max_events is not None
        if len(self.trace) > MIN_WIDTH * self.max_events and not self.finished \
                and self.events_so_far() > self.max_events:
            self._finish_run("running", f"event limit: more than {self.max_events} events")

    def events_so_far(self) -> int:
        """How many events have been recorded (counted on from the last call)."""
        n, pos = count_events(self.trace, *self._counted)
        self._counted = (n, pos)
        return n
