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
>>> header, events = read_lines(io.StringIO(out.getvalue()), "<mem>")
>>> header["status"], [e["kind"] for e in events]
('ok', ['input', 'stop'])
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from ..errors import RSError
from ._trace import FIELDS, FORMAT, VERSION, event_dict, unflatten

__all__ = ["CUT_SHORT", "FLUSH_SLOTS", "LAYOUT", "RESULT_FIELDS", "TraceWriter", "read_lines",
           "streaming"]

#: slots of the kernel's flat record written out at once (about 10,000 events)
FLUSH_SLOTS = 1 << 16
#: the header's ``layout`` of a trace written as JSON lines
LAYOUT = "lines"
CUT_SHORT = "the trace has no result line (cut short)"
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


def read_lines(lines: Iterable[str], where: str) -> tuple[dict[str, Any],
                                                          list[dict[str, Any]]]:
    """The header (with the result line's fields) and the events of a trace in JSON
    lines; a malformed line is an :class:`RSError` naming its line number."""
    header: dict[str, Any] | None = None
    events: list[dict[str, Any]] = []
    result: dict[str, Any] | None = None
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as e:
            raise RSError(f"cannot read {where}: line {number} is not JSON ({e.msg})") \
                from None
        if header is None:
            if not isinstance(obj, dict) or obj.get("format") != FORMAT:
                raise RSError(f"{where} is not a robotschemas trace (saved by rs run "
                              "--trace)")
            header = obj
            continue
        if result is not None:
            raise RSError(f"{where}: line {number} comes after the result line")
        if isinstance(obj, dict) and set(obj) == {"result"} and isinstance(obj["result"],
                                                                         dict):
            result = obj["result"]
        elif isinstance(obj, dict) and obj.get("kind") in FIELDS \
                and isinstance(obj.get("t"), int | float):
            events.append(obj)
        else:
            raise RSError(f"{where}: line {number} is not an event")
    if header is None:
        raise RSError(f"cannot read {where}: the file is empty")
    if header.get("version") != VERSION:
        raise RSError(f"{where}: trace format version {header.get('version')} is not "
                      f"supported (this is version {VERSION})")
    header = {k: v for k, v in header.items() if k not in ("format", "version", "layout")}
    if result is None:
        last = events[-1]["t"] if events else 0.0
        result = {"status": "running", "reason": CUT_SHORT, "time": last}
    header.update((k, v) for k, v in result.items() if k != "events")
    return header, events
