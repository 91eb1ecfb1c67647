"""What the page is given: a trace's header and events in a compact form, and the plan.

Events are laid out flat, as the kernel keeps them: a kind code, the time, then the
kind's fields in the order of :data:`FIELDS`.  Instance ids (``id``, ``parent``,
``by``) and ``site`` are numbers (-1 for none), ``visible`` is 0 or 1, and every other
field is an index into one table of distinct JSON values (``vals``: names, labels,
values, bindings), so that a run of 10^5 events is a few numbers per event.  Fields
an event has beyond its kind's (a distributed run names each event's ``node``) go to
``extra`` as ``[event index, value index]`` pairs.

Examples
--------
>>> enc = Encoder()
>>> enc.encode([{"kind": "input", "t": 2.0, "port": "a", "value": 1},
...             {"kind": "read", "t": 2.5, "id": 2, "port": "a", "value": 1}])
([5, 2, 0, 1, 2, 2.5, 2, 0, 1], [])
>>> enc.vals
['a', 1]
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ...errors import RSError
from ...kernel import Trace
from ...kernel._trace import FIELDS as _TRACE_FIELDS
from ...syntax import ast as A
from .tree import TreeNode, instance_tree, match_steps, plan_tree

__all__ = ["FIELDS", "KINDS", "Encoder", "PlanSource", "find_program", "run_data",
           "tree_for"]

#: the fields of each kind of event, as the kernel records them (``kernel/_trace.py``)
FIELDS: dict[str, tuple[str, ...]] = dict(_TRACE_FIELDS)
KINDS = tuple(FIELDS)
_CODE = {k: i for i, k in enumerate(KINDS)}
_NUMERIC = frozenset({"id", "parent", "site", "by"})


def _time(t: Any) -> int | float:
    t = round(float(t), 9)
    return int(t) if t.is_integer() and abs(t) < 2 ** 53 else t


class Encoder:
    """Encodes events one batch after another, with one growing table of values (a
    live run sends each batch with the values that are new in it)."""

    def __init__(self) -> None:
        self.vals: list[Any] = []
        self._index: dict[str, int] = {}
        self.count = 0

    def val(self, v: Any) -> int:
        if v is None:
            return -1
        key = json.dumps(v, sort_keys=True, separators=(",", ":"), default=str)
        found = self._index.get(key)
        if found is None:
            found = self._index[key] = len(self.vals)
            self.vals.append(json.loads(key))
        return found

    def encode(self, events: Iterable[dict[str, Any]]) -> tuple[list[Any], list[list[int]]]:
        """The flat numbers of ``events`` and their ``extra`` pairs."""
        flat: list[Any] = []
        extra: list[list[int]] = []
        for e in events:
            kind = e["kind"]
            fields = FIELDS[kind]
            flat.append(_CODE[kind])
            flat.append(_time(e["t"]))
            for name in fields:
                v = e.get(name)
                if name in _NUMERIC:
                    flat.append(-1 if v is None else int(v))
                elif name == "visible":
                    flat.append(1 if v else 0)
                else:
                    flat.append(self.val(v))
            if len(e) > len(fields) + 2:
                others = {k: v for k, v in e.items() if k not in fields and k not in
                          ("kind", "t")}
                if others:
                    extra.append([self.count, self.val(others)])
            self.count += 1
        return flat, extra


class PlanSource:
    """The program a trace came from, as found: its path and text (or the program
    already parsed), or why not."""

    def __init__(self, path: str | None, text: str | None, note: str = "",
                 program: A.Program | None = None) -> None:
        self.path, self.text, self.note, self.program = path, text, note, program


def find_program(header: dict[str, Any], trace_path: str | None = None,
                 given: str | None = None) -> PlanSource:
    """The program of a trace: ``given``, else the header's ``program`` as written
    (relative to the working directory) or beside the trace file.  A program whose
    SHA-256 differs from the header's ``source_sha256`` is not used (the places of the
    trace may no longer be those of the file)."""
    recorded = header.get("program")
    candidates: list[Path] = []
    if given is not None:
        candidates.append(Path(given))
    elif isinstance(recorded, str) and recorded and not recorded.startswith("<"):
        candidates.append(Path(recorded))
        if trace_path is not None:
            candidates.append(Path(trace_path).parent / Path(recorded).name)
    if not candidates:
        return PlanSource(None, None, "the trace names no program file")
    for path in candidates:
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            continue
        sha = header.get("source_sha256")
        if sha and hashlib.sha256(text.encode()).hexdigest() != sha:
            return PlanSource(str(path), None, f"{path} has changed since the trace was "
                              "recorded (its SHA-256 differs)")
        return PlanSource(str(path), text)
    return PlanSource(None, None, f"the program {candidates[0]} is not found")


def tree_for(header: dict[str, Any], events: list[dict[str, Any]],
             source: PlanSource) -> tuple[list[TreeNode], str]:
    """The plan tree for a trace and where it comes from (a note when the program
    could not be used and the tree shows only the places the trace names)."""
    from ...loader import read_source, resolve_target

    recorded = header.get("sites")
    sites = [str(s) for s in recorded] if isinstance(recorded, list) else None
    if source.program is not None or (source.text is not None and source.path is not None):
        try:
            prog = source.program
            if prog is None:
                assert source.path is not None and source.text is not None
                prog = read_source(source.path, source.text).program
            name = header.get("definition")
            term = header.get("term")
            if name:
                model, target = resolve_target(prog, str(name), None, results=True)
            elif isinstance(term, str) and term:
                model, target = resolve_target(prog, None, term)
            else:
                raise RSError("the trace names no definition or term")
            return plan_tree(model, target, sites), ""
        except RSError as e:
            return instance_tree(events, sites or []), f"the program could not be used ({e})"
    return instance_tree(events, sites or []), source.note


def run_data(trace: Trace, tree: list[TreeNode], *, note: str = "",
             title: str = "") -> dict[str, Any]:
    """The page's data for a trace (a run, or a counterexample of ``rs verify``)."""
    header = dict(trace.header)
    enc = Encoder()
    events = trace.events()
    flat, extra = enc.encode(events)
    cex = header.get("counterexample")
    data: dict[str, Any] = {
        "page": "cex" if isinstance(cex, dict) else "run",
        "title": title or _title(header),
        "header": header,
        "tree": [n.to_json() for n in tree],
        "tree_note": note,
        "kinds": list(KINDS),
        "fields": {k: list(v) for k, v in FIELDS.items()},
        "vals": enc.vals,
        "ev": flat,
        "extra": extra,
    }
    if isinstance(cex, dict):
        steps = [s for s in cex.get("steps") or [] if isinstance(s, dict)]
        data["cex_nodes"] = match_steps(tree, [str(s.get("subterm", "")) for s in steps])
    return data


def _title(header: dict[str, Any]) -> str:
    what = header.get("definition") or header.get("term") or "run"
    program = header.get("program") or ""
    return f"{what} ({program})" if program else str(what)
