"""Reading and writing the Aldebaran ``.aut`` format (CADP, mCRL2).

The format is a header line ``des (initial, number_of_transitions, number_of_states)``
followed by one line ``(source,"label",target)`` per transition.  Statuses have no
place in the format, so an ended state is written with a self-loop labelled ``ok`` or
``abort``; on reading, such self-loops become statuses again and are removed.  On input
labels may also be unquoted, and ``i`` (the CADP name) is read as ``tau``.

Examples
--------
>>> import io
>>> from robotschemas.semantics.lts import LTS, OK
>>> lts = LTS.from_edges(2, [(0, "a?1", 1)], status=[0, OK])
>>> buf = io.StringIO()
>>> write_aut(lts, buf)
>>> print(buf.getvalue(), end="")
des (0, 2, 2)
(0,"a?1",1)
(1,"ok",1)
>>> back = read_aut(io.StringIO(buf.getvalue()))
>>> list(back.transitions()), back.status.tolist()
([(0, 'a?1', 1)], [0, 1])
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
from typing import IO, Any

import numpy as np

from robotschemas.equivalence._common import check_lts
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING, STATUS_NAMES, TAU

__all__ = ["AutFormatError", "read_aut", "write_aut"]

_HEADER = re.compile(r"^\s*des\s*\(\s*(\d+)\s*,\s*(\d+)\s*,\s*(\d+)\s*\)\s*$")
_RESERVED = ("ok", "abort")


class AutFormatError(ValueError):
    """A malformed ``.aut`` file; ``line`` is the 1-based line number."""

    def __init__(self, line: int, message: str) -> None:
        super().__init__(f"line {line}: {message}")
        self.line = line


def write_aut(lts: LTS, path_or_file: str | os.PathLike[str] | IO[str]) -> None:
    """Write ``lts`` in ``.aut`` format to a path or an open text file.

    Raises
    ------
    ValueError
        If a label contains a double quote or a line break, or is ``ok``/``abort``
        (those name the end-status self-loops).
    """
    check_lts(lts)
    for text in lts.labels:
        if '"' in text or "\n" in text or "\r" in text:
            raise ValueError(f"lts label {text!r} cannot be written in .aut format")
        if text in _RESERVED:
            raise ValueError(f"lts label {text!r} is reserved for end statuses in .aut files")
    ended = np.flatnonzero(lts.status != RUNNING).tolist()
    lines = [f"des ({lts.initial}, {lts.num_transitions + len(ended)}, {lts.num_states})"]
    lines.extend(f'({s},"{a}",{t})' for s, a, t in lts.transitions())
    lines.extend(f'({s},"{STATUS_NAMES[int(lts.status[s])]}",{s})' for s in ended)
    text = "\n".join(lines) + "\n"
    if isinstance(path_or_file, str | os.PathLike):
        with open(path_or_file, "w", encoding="utf-8") as fh:
            fh.write(text)
    elif hasattr(path_or_file, "write"):
        path_or_file.write(text)
    else:
        raise TypeError(
            f"path_or_file must be a path or a text file, not {type(path_or_file).__name__}"
        )


def read_aut(path_or_file: str | os.PathLike[str] | IO[str] | Any) -> LTS:
    """Read an ``.aut`` file from a path or an open text file.

    Raises
    ------
    AutFormatError
        With the line number, for a bad header, a bad transition line, a state number
        out of range, a wrong transition count or conflicting end statuses.
    """
    if isinstance(path_or_file, str | os.PathLike):
        with open(path_or_file, encoding="utf-8") as fh:
            return _parse(fh)
    if hasattr(path_or_file, "read"):
        return _parse(path_or_file)
    raise TypeError(
        f"path_or_file must be a path or a text file, not {type(path_or_file).__name__}"
    )


def _parse(lines: Iterable[str]) -> LTS:
    header: tuple[int, int, int] | None = None
    edges: list[tuple[int, str, int]] = []
    status: list[int] = []
    count = 0
    last = 0
    for number, raw in enumerate(lines, start=1):
        last = number
        line = raw.strip()
        if not line:
            continue
        if header is None:
            match = _HEADER.match(line)
            if match is None:
                raise AutFormatError(
                    number, f"expected 'des (initial, transitions, states)', got {line[:60]!r}"
                )
            header = (int(match[1]), int(match[2]), int(match[3]))
            if header[2] == 0:
                raise AutFormatError(number, "the LTS must have at least one state")
            if header[0] >= header[2]:
                raise AutFormatError(number, f"initial state {header[0]} is not below {header[2]}")
            status = [RUNNING] * header[2]
            continue
        s, label, t = _transition(line, number, header[2])
        count += 1
        if label in _RESERVED and s == t:
            new = OK if label == "ok" else ABORT
            if status[s] not in (RUNNING, new):
                raise AutFormatError(number, f"state {s} is marked both ok and abort")
            status[s] = new
        else:
            edges.append((s, label, t))
    if header is None:
        raise AutFormatError(max(last, 1), "empty file: no 'des' header")
    if count != header[1]:
        raise AutFormatError(
            last, f"the header announces {header[1]} transitions but the file has {count}"
        )
    return LTS.from_edges(header[2], edges, status=status, initial=header[0])


def _transition(line: str, number: int, n: int) -> tuple[int, str, int]:
    if not (line.startswith("(") and line.endswith(")")):
        raise AutFormatError(number, f"expected '(source,\"label\",target)', got {line[:60]!r}")
    body = line[1:-1]
    first, last = body.find(","), body.rfind(",")
    if first < 0 or first == last:
        raise AutFormatError(number, f"expected three fields, got {line[:60]!r}")
    fields = (body[:first].strip(), body[first + 1 : last].strip(), body[last + 1 :].strip())
    try:
        s, t = int(fields[0]), int(fields[2])
    except ValueError:
        raise AutFormatError(number, f"state numbers must be integers, got {line[:60]!r}") from None
    for x in (s, t):
        if not 0 <= x < n:
            raise AutFormatError(number, f"state {x} is out of range 0..{n - 1}")
    label = fields[1]
    if label.startswith('"'):
        if len(label) < 2 or not label.endswith('"') or '"' in label[1:-1]:
            raise AutFormatError(number, f"badly quoted label {label[:60]!r}")
        label = label[1:-1]
    elif '"' in label:
        raise AutFormatError(number, f"badly quoted label {label[:60]!r}")
    if not label:
        raise AutFormatError(number, "empty label")
    if label == "i":
        label = TAU
    return s, label, t
