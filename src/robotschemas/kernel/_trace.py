"""The record of a run: every event with its time, saved and loaded as JSON.

Events (each a JSON object with ``kind`` and ``t``, the kernel time in units):

========== ==================================================================
create     ``id``, ``name`` (schema or primitive), ``label`` (with the evaluated
           arguments), ``parent`` (id of the enclosing instance), ``site`` (the
           place in the plan, an index into ``sites``), ``args``
end        ``id``, ``status`` (ok, abort, or stopped: still running when the run
           stopped), ``cause`` (self, killed, error, abort, stopped), ``bindings``
read       ``id``, ``port``, ``value``: an instance took a value from its slot
write      ``id``, ``port``, ``value``: an instance filled its slot
transfer   ``via`` (the connection's label name), ``value``, ``visible`` (false
           inside an assemblage)
input      ``port``, ``value``: the environment wrote a top-level input
output     ``port``, ``value``: the environment read a top-level output
kill       ``by`` (enclosing instance), ``op`` (the operator), ``victims`` (ids)
error      ``id`` (0: the environment), ``message``, ``traceback``
note       ``id``, ``message``
stop       ``status``, ``reason``
========== ==================================================================

Examples
--------
>>> t = Trace({"status": "ok"}, [("input", 0.0, "a", 1), ("output", 1.0, "b", 1)])
>>> [e["kind"] for e in t.events()], t.events()[1]["value"]
(['input', 'output'], 1)
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from ..errors import RSError

__all__ = ["CUT_SHORT", "FIELDS", "FORMAT", "LAYOUT", "MIN_WIDTH", "RECORDED_OUTPUTS", "VERSION",
           "WIDTH", "Trace", "count_events", "event_dict", "label_of", "read_lines",
           "unflatten"]

FORMAT = "robotschemas-trace"
VERSION = 1
#: the header's ``layout`` of a trace written as JSON lines (``_stream``)
LAYOUT = "lines"
#: the reason of a trace in JSON lines without its result line
CUT_SHORT = "the trace has no result line (cut short)"
#: the header's ``recorded`` of a run whose trace was off (``run(..., trace=False)``):
#: only input, output, error, note and stop events were kept
RECORDED_OUTPUTS = "outputs"

#: each event kind's fields, in the order the kernel records them
FIELDS: dict[str, tuple[str, ...]] = {
    "create": ("id", "name", "label", "parent", "site", "args"),
    "end": ("id", "status", "cause", "bindings"),
    "read": ("id", "port", "value"),
    "write": ("id", "port", "value"),
    "transfer": ("via", "value", "visible"),
    "input": ("port", "value"),
    "output": ("port", "value"),
    "kill": ("by", "op", "victims"),
    "error": ("id", "message", "traceback"),
    "note": ("id", "message"),
    "stop": ("status", "reason"),
}


CREATE, END, READ, WRITE, TRANSFER = "create", "end", "read", "write", "transfer"
INPUT, OUTPUT, KILL, ERROR, NOTE, STOP = "input", "output", "kill", "error", "note", "stop"

#: slots one event takes in the kernel's flat record: its kind, its time, its fields
WIDTH = {kind: 2 + len(fields) for kind, fields in FIELDS.items()}
MIN_WIDTH = min(WIDTH.values())


def count_events(flat: list[Any], count: int = 0, pos: int = 0) -> tuple[int, int]:
    """Count the events of a flat record from ``pos`` on: ``(count, end position)``.

    The kernel records an event as its kind, time and fields laid out one after another
    in one list (no tuple per event: a run of a million events keeps 40 % less
    memory and runs faster for it).

    >>> count_events(["input", 0.0, "a", 1, "output", 1.0, "b", 1])
    (2, 8)
    """
    n = len(flat)
    width = WIDTH
    while pos < n:
        pos += width[flat[pos]]
        count += 1
    return count, pos


def unflatten(flat: list[Any], pos: int = 0) -> Iterator[tuple[Any, ...]]:
    """The events of a flat record from ``pos`` on, one tuple each.

    >>> list(unflatten(["input", 0.0, "a", 1, "stop", 1.0, "ok", ""]))
    [('input', 0.0, 'a', 1), ('stop', 1.0, 'ok', '')]
    """
    n = len(flat)
    width = WIDTH
    while pos < n:
        w = width[flat[pos]]
        yield tuple(flat[pos:pos + w])
        pos += w


def event_dict(raw: tuple[Any, ...]) -> dict[str, Any]:
    """The JSON form of one recorded event."""
    kind = raw[0]
    out: dict[str, Any] = {"kind": kind, "t": raw[1]}
    for name, value in zip(FIELDS[kind], raw[2:], strict=False):
        out[name] = dict(value) if isinstance(value, dict) else (
            list(value) if isinstance(value, list) else value)
    if kind == "end" and out.get("bindings") is None:
        out["bindings"] = {}  # recorded as None when empty
    elif kind == "create" and not isinstance(out["label"], str):
        out["label"], out["args"] = label_of(raw), None
    return out


def label_of(raw: tuple[Any, ...]) -> str:
    """The label of a recorded ``create`` event.  An ``OUT`` is recorded with its
    blueprint in the label field and the value it writes in the args field, and its
    label (``OUT[p, 3]``) is made from them here, when the trace is read."""
    label = raw[4]
    if isinstance(label, str):
        return label
    return str(label.label_for(raw[7]))


class Trace:
    """The events of one run plus a header (program, seed, status, ...)."""

    def __init__(self, header: dict[str, Any], raw: Iterable[tuple[Any, ...]] = (),
                 events: list[dict[str, Any]] | None = None,
                 flat: list[Any] | None = None, *, file: str | Path | None = None,
                 count: int | None = None) -> None:
        """From the kernel's flat record (``flat``), from event tuples (``raw``, laid out
        flat here), from loaded event dicts (``events``), or from the file a run
        streamed its events to (``file``, read when the events are first asked for;
        ``count`` events)."""
        self.header = header
        if flat is None:
            flat = [field for event in raw for field in event]
        self._flat = flat  # read into dicts when first asked for
        self._events = events
        self._count: int | None = count
        self.file = None if file is None else str(file)

    def __len__(self) -> int:
        if self._events is not None:
            return len(self._events)
        if self._count is None:
            self._count = count_events(self._flat)[0]
        return self._count

    def events(self) -> list[dict[str, Any]]:
        """Every event as a dict (see the module doc); a streamed trace is read from its
        file now."""
        if self._events is None:
            if self.file is not None:
                self._events = Trace.load(self.file).events()
            else:
                self._events = [event_dict(r) for r in unflatten(self._flat)]
            self._flat = []  # the dicts are the trace from now on
        return self._events

    def of_kind(self, *kinds: str) -> list[dict[str, Any]]:
        return [e for e in self.events() if e["kind"] in kinds]

    @property
    def sites(self) -> list[str]:
        return list(self.header.get("sites", []))

    def to_json(self) -> dict[str, Any]:
        return {"format": FORMAT, "version": VERSION, **self.header,
                "events": self.events()}

    def save(self, path: str | Path) -> None:
        try:
            with open(path, "w", encoding="utf-8") as f:
                json.dump(self.to_json(), f, indent=None, separators=(",", ":"))
                f.write("\n")
        except OSError as e:
            raise RSError(f"cannot write {path}: {e.strerror}") from None

    @staticmethod
    def from_json(data: Any, where: str = "<trace>") -> Trace:
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise RSError(f"{where} is not a robotschemas trace (saved by rs run --trace)")
        if data.get("version") != VERSION:
            raise RSError(f"{where}: trace format version {data.get('version')} is not "
                          f"supported (this is version {VERSION})")
        events = data.get("events")
        if not isinstance(events, list) or not all(
                isinstance(e, dict) and e.get("kind") in FIELDS and
                isinstance(e.get("t"), int | float) for e in events):
            raise RSError(f"{where}: malformed events")
        header = {k: v for k, v in data.items() if k not in ("format", "version", "events")}
        return Trace(header, events=events)

    @staticmethod
    def load(path: str | Path) -> Trace:
        """Read a trace in either form, told apart by content: one JSON object with its
        ``events`` (:meth:`save`), or JSON lines (a header line whose ``layout`` is
        ``lines``, then one event per line, as ``rs run --trace`` streams them)."""
        where = str(path)
        try:
            with open(path, encoding="utf-8") as f:
                first = f.readline()
                try:
                    head = json.loads(first)
                except json.JSONDecodeError:
                    head = None  # an object spread over several lines
                if isinstance(head, dict) and head.get("layout") == LAYOUT \
                        and "events" not in head:
                    header, events = read_lines(itertools.chain([first], f), where)
                    return Trace(header, events=events)
                data = head if isinstance(head, dict) and "events" in head \
                    else json.loads(first + f.read())
        except FileNotFoundError:
            raise RSError(f"cannot read {path}: no such file") from None
        except json.JSONDecodeError as e:
            raise RSError(f"cannot read {path}: not JSON ({e.msg}, line {e.lineno})") \
                from None
        except UnicodeDecodeError:
            raise RSError(f"cannot read {path}: not UTF-8 text") from None
        except OSError as e:
            raise RSError(f"cannot read {path}: {e.strerror}") from None
        return Trace.from_json(data, where)


def read_lines(lines: Iterable[str], where: str) -> tuple[dict[str, Any],
                                                          list[dict[str, Any]]]:
    """The header (with the result line's fields) and the events of a trace in JSON
    lines (written by ``_stream.TraceWriter``: a header line, one line per event, a
    result line); a malformed line is an :class:`RSError` naming its line number.  A
    file without its result line reads as a run still ``running`` (:data:`CUT_SHORT`)."""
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
