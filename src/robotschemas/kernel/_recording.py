"""Recording a run: the kernel's flat event record (``_trace``), mixed into the kernel.

Every event is appended as its kind, its time and its fields, one after another in one
list (``_trace.WIDTH`` gives each kind's size); the trace turns them into dicts only
when read.  Only instances and primitives get ids; operators appear through ``kill``
events.

Two modes change what is kept.  With ``full`` off (``run(..., trace=False)``, ``rs run
--trace off``) only the events the environment sees (``input``, ``output``), the
diagnostics (``error``, ``note``) and the ``stop`` are recorded; ids are given all the
same (``EXISTS`` binds them).  With a ``stream`` (``_stream.TraceWriter``) the record
is a buffer: between steps, once it holds more than ``flush_at`` slots, its events are
written out and it is emptied (kept, when an observer reads it while the run goes on).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

from ._core import STATUS_TEXT, Proc
from ._stream import FLUSH_SLOTS, TraceWriter
from ._trace import CREATE, END, ERROR, KILL, MIN_WIDTH, NOTE, OUTPUT, WIDTH, count_events
from ._why import describe_part

__all__ = ["Recording", "event_limit_reason"]


def event_limit_reason(n: int) -> str:
    """The reason of a run stopped by its event bound ``n``.

    >>> event_limit_reason(1), event_limit_reason(1000)
    ('event limit: 1 event', 'event limit: 1000 events')
    """
    return f"event limit: {n} event{'s' if n != 1 else ''}"


class Recording:
    """The recording half of the kernel (see the module doc)."""

    trace: list[Any]
    next_id: int
    errors: list[tuple[int, str]]
    outputs: list[Any]
    max_events: int | None
    finished: bool
    _counted: tuple[int, int]
    _victims: list[list[int]]
    #: whether every event is recorded (else only input, output, error, note, stop)
    full: bool = True
    #: where the events go while the run goes on (None: kept in ``trace``)
    stream: TraceWriter | None = None
    #: flush the record to the stream once it holds more slots than this
    flush_at: int = 1 << 62
    #: keep the record when flushing (an observer reads it while the run goes on)
    keep_trace: bool = False
    _written = 0  # slots of ``trace`` already written to the stream
    #: events not recorded (``full`` off), counted for the event limit
    unrecorded = 0
    _flushed = 0  # events written to the stream and removed from ``trace``
    #: the last error recorded and the process it ended (what ``_why`` quotes)
    last_error: tuple[Any, str] | None = None
    #: the notes and errors, as ``(kind, time, id, message, who)`` (``who``: the process
    #: as ``_why.describe_part`` names it, None for an environment), for the report
    said: list[tuple[str, float, int, str, dict[str, Any] | None]]
    _whos: dict[int, dict[str, Any]]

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
        if self.full:
            self.trace.extend((CREATE, self.now(), proc.id, name, label, proc.cx.owner,
                               site, args or None))
        else:
            self.unrecorded += 1

    def record_end_id(self, pid: int, status: int, cause: str, binds: Any) -> None:
        """Record the end of the process with id ``pid`` (an instance that handed its
        place over to a tail call exists only as that id)."""
        if not self.full:
            self.unrecorded += 1
            return
        text = "stopped" if cause == "stopped" else STATUS_TEXT[status]
        self.trace.extend((END, self.now(), pid, text, cause, binds))
        if cause == "killed" and self._victims:
            self._victims[-1].append(pid)

    @contextmanager
    def killing(self, proc: Proc, op: str) -> Iterator[None]:
        victims: list[int] = []
        if self.full:
            self.trace.extend((KILL, self.now(), proc.cx.owner, op, victims))
        else:
            self.unrecorded += 1
        self._victims.append(victims)
        try:
            yield
        finally:
            self._victims.pop()

    def record_error(self, proc: Proc | None, message: str, tb: str | None = None) -> None:
        """An error of ``proc`` (an operator's belongs to its enclosing instance; 0 is
        the run's environment, or the top level)."""
        pid = (proc.id or proc.cx.owner or 0) if proc is not None else 0
        t = self.now()
        self.errors.append((pid, message))
        self.last_error = (proc, message)
        self.said.append((ERROR, t, pid, message, self._who(proc)))
        self.trace.extend((ERROR, t, pid, message, tb))

    def record_note(self, proc: Proc | None, message: str) -> None:
        pid = proc.id if proc is not None else 0
        t = self.now()
        self.said.append((NOTE, t, pid, message, self._who(proc)))
        self.trace.extend((NOTE, t, pid, message))

    def _who(self, proc: Proc | None) -> dict[str, Any] | None:
        if proc is None:
            return None
        if not proc.id:  # an operator
            return describe_part(proc)
        who = self._whos.get(proc.id)
        if who is None:
            who = self._whos[proc.id] = describe_part(proc)
        return who

    def _check_events(self) -> None:
        """The event bound: once a step has recorded ``max_events`` events or more, the
        run stops, and :meth:`cut_to_bound` keeps the first ``max_events - 1`` of them
        (the ``stop`` event is the last one)."""
        assert self.max_events is not None
        elsewhere = self._flushed + self.unrecorded  # events counted but not in ``trace``
        if len(self.trace) >= MIN_WIDTH * (self.max_events - elsewhere) \
                and not self.finished:
            below = self._counted  # fewer than max_events events: where the cut starts
            if self.events_so_far() >= self.max_events:
                self._counted = below
                self._finish_run("running", event_limit_reason(self.max_events))

    def cut_to_bound(self) -> bool:
        """Keep only the first ``max_events - 1`` events (the run's ``stop`` comes
        next); whether any were cut.  What the cut events recorded in the run's
        outputs and errors goes with them.  The events already written to a stream
        came before the step that reached the bound (a flush happens between steps,
        below the bound), so the cut is in the record; with the trace off nothing is
        cut, as the events left out cannot be (the run stops after the step that
        reached the bound)."""
        if self.max_events is None or self.unrecorded:
            return False
        keep = self.max_events - 1 - self._flushed
        count, pos = self._counted
        if count > keep:
            count, pos = 0, 0
        trace = self.trace
        n = len(trace)
        while pos < n and count < keep:
            pos += WIDTH[trace[pos]]
            count += 1
        if pos >= n:
            return False
        outputs = errors = notes = 0
        i = pos
        while i < n:
            kind = trace[i]
            outputs += kind == OUTPUT
            errors += kind == ERROR
            notes += kind == NOTE
            i += WIDTH[kind]
        del trace[pos:]
        self._counted = (count, pos)
        if outputs:
            del self.outputs[len(self.outputs) - outputs:]
        if errors:
            del self.errors[len(self.errors) - errors:]
        if errors or notes:
            del self.said[len(self.said) - errors - notes:]
        return True

    def events_so_far(self) -> int:
        """How many events have been recorded (counted on from the last call), those
        already written to the stream included."""
        n, pos = count_events(self.trace, *self._counted)
        self._counted = (n, pos)
        return self._flushed + self.unrecorded + n

    def start_stream(self, stream: TraceWriter, keep: bool = False) -> None:
        """Write the events to ``stream`` as the run goes on (``keep``: and keep them)."""
        self.stream = stream
        self.keep_trace = keep
        self.flush_at = FLUSH_SLOTS

    def flush_trace(self) -> None:
        """Write the events recorded since the last flush to the stream; empty the
        record unless it is kept.  Called between steps only (no event is still being
        filled in then, such as a ``kill``'s victims)."""
        stream = self.stream
        if stream is None:
            return
        trace = self.trace
        stream.write(trace[self._written:] if self._written else trace)
        if self.keep_trace:
            self._written = len(trace)
            self.flush_at = self._written + FLUSH_SLOTS
            return
        self._flushed = self.events_so_far()
        self._counted = (0, 0)
        trace.clear()
