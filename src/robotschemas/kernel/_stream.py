"""A run's trace as JSON lines, written while the run goes on and read back.

``rs run --trace F`` (``run(..., trace_to=F)``) streams the events to ``F`` as they
happen, so that a run of millions of events keeps its memory bounded: the kernel's flat
record (``_trace``) is a buffer that is written out and emptied between steps once it
holds :data:`FLUSH_SLOTS` slots.  The file is

* one **header** line: ``format``, ``version``, ``"layout": "lines"`` and the header
  fields known before the run (``program``, ``definition``, ``term``, ``seed``,
  ``clock``, ``sites``, ...);
* one line per **event**, each the JSON object of the one-object form (``_trace``);
* one **result** line, ``{"result": {...}}``: ``status``, ``reason``, ``time``,
  ``bindings``, ``waiting`` and ``events`` (how many were written).

A file without its result line (the process was killed while it wrote) is read as a
run that was still ``running``, with the reason ``the trace has no result line (cut
short)``: every event in it still happened.

Examples
--------
>>> import io
>>> out = io.StringIO()
>>> w = TraceWriter(out, "<mem>", {"seed": 0})
>>> w.write(["input", 0.0, "a", 1, "stop", 0.0, "ok", ""])
>>> w.finish({"status": "ok"})
>>> [line[:16] for line in out.getvalue().splitlines()][1:]
['{"kind":"input",', '{"kind":"stop","', '{"result":{"stat']
>>> from ._trace import read_lines
>>> header, events = read_lines(io.StringIO(out.getvalue()), "<mem>")
>>> header["status"], [e["kind"] for e in events]
('ok', ['input', 'stop'])
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from ..errors import RSError
from ._trace import FORMAT, LAYOUT, VERSION, event_dict, unflatten

__all__ = ["FLUSH_SLOTS", "RESULT_FIELDS", "TraceWriter", "streaming"]

#: slots of the kernel's flat record written out at once (about 10,000 events)
FLUSH_SLOTS = 1 << 16
#: the header fields known only when the run is over: the result line's
RESULT_FIELDS = ("status", "reason", "time", "bindings", "waiting")

_ENCODE = json.JSONEncoder(separators=(",", ":"), ensure_ascii=False).encode


class TraceWriter:
    """Writes one run's trace as JSON lines to the open text file ``out``.

    A write that fails (a full disk) is kept in :attr:`error` and stops the writing,
    never the run: the kernel reports it when the run is over.
    """

    def __init__(self, out: IO[str], where: str, header: dict[str, Any]) -> None:
        self.out = out
        self.where = where
        self.events = 0
        self.error: str | None = None
        self._put({"format": FORMAT, "version": VERSION, "layout": LAYOUT, **header})

    def _put(self, obj: Any) -> None:
        if self.error is None:
            try:
                self.out.write(_ENCODE(obj) + "\n")
            except OSError as e:
                self.error = f"cannot write {self.where}: {e.strerror}"

    def write(self, flat: list[Any]) -> None:
        """Write the events of the kernel's flat record ``flat`` (which the caller then
        empties)."""
        if self.error is not None:
            return
        lines = [_ENCODE(event_dict(raw)) for raw in unflatten(flat)]
        self.events += len(lines)
        if lines:
            try:
                self.out.write("\n".join(lines) + "\n")
            except OSError as e:
                self.error = f"cannot write {self.where}: {e.strerror}"

    def finish(self, result: dict[str, Any]) -> None:
        """Write the result line and flush (the caller closes the file)."""
        self._put({"result": {**result, "events": self.events}})
        if self.error is None:
            try:
                self.out.flush()
            except OSError as e:
                self.error = f"cannot write {self.where}: {e.strerror}"


@contextmanager
def streaming(path: str | Path | None, header: dict[str, Any]
              ) -> Iterator[TraceWriter | None]:
    """A :class:`TraceWriter` to ``path`` (None: no file, and None is given), closed
    afterwards; a file that cannot be opened or written is an :class:`RSError`."""
    if path is None:
        yield None
        return
    try:
        out = open(path, "w", encoding="utf-8")  # noqa: SIM115 (closed below)
    except OSError as e:
        raise RSError(f"cannot write {path}: {e.strerror}") from None
    writer = TraceWriter(out, str(path), header)
    try:
        yield writer
    finally:
        try:
            out.close()
        except OSError as e:
            writer.error = writer.error or f"cannot write {path}: {e.strerror}"
    if writer.error is not None:
        raise RSError(writer.error)
