"""The line-by-line ``.aut`` reader: the reference for the vectorised one in ``aut``.

:func:`read_aut_lines` reads a file one line at a time in plain Python.  It is slow
(about 5 microseconds a line) but simple, so it is kept as the reference the fast
reader is tested against, and :func:`parse_transition` is what the fast reader uses for
the lines it does not take itself (spaces, unusual quoting, errors), so that both give
the same message for the same line.

Examples
--------
>>> lts = read_aut_lines(['des (0, 2, 2)', '(0, "a", 1)', '(1,ok,1)'])
>>> list(lts.transitions()), lts.status.tolist()
([(0, 'a', 1)], [0, 1])
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from robotschemas.errors import RSError
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING, TAU

__all__ = [
    "ISOLATED_LIMIT",
    "RESERVED",
    "AutFormatError",
    "check_state_count",
    "decode_line",
    "parse_header",
    "parse_transition",
    "read_aut_lines",
]

_HEADER = re.compile(r"^\s*des\s*\(\s*(\d+)\s*,\s*(\d+)\s*,\s*(\d+)\s*\)\s*$")
#: the largest number a header or a transition may give (numbers are checked as read)
_MAX_DIGITS = 18
RESERVED = ("ok", "abort")
#: states that no transition mentions are allowed, but at most this many beyond the
#: ``2 m + 1`` the ``m`` transitions could touch: the header's state count is a claim,
#: never a size to allocate
ISOLATED_LIMIT = 1_000_000


class AutFormatError(RSError, ValueError):
    """A malformed ``.aut`` file; ``line`` is the 1-based line number."""

    def __init__(self, line: int, message: str) -> None:
        super().__init__(f"line {line}: {message}")
        self.line = line
        self.message = message


def decode_line(raw: bytes, number: int) -> str:
    """Line ``number`` as text without surrounding blanks; not UTF-8 is an error."""
    try:
        return raw.decode("utf-8").strip()
    except UnicodeDecodeError as e:
        raise AutFormatError(
            number, f"not UTF-8 text (byte 0x{raw[e.start]:02x} at column {e.start + 1})"
        ) from None


def parse_header(line: str, number: int) -> tuple[int, int, int]:
    """``(initial, transitions, states)`` of a ``des`` line, checked for sense."""
    match = _HEADER.match(line)
    if match is None:
        raise AutFormatError(
            number, f"expected 'des (initial, transitions, states)', got {line[:60]!r}"
        )
    for text in match.groups():
        if len(text.lstrip("0")) > _MAX_DIGITS:
            raise AutFormatError(number, f"number {text[:30]}... in the header is too large")
    initial, count, states = (int(g) for g in match.groups())
    if states == 0:
        raise AutFormatError(number, "the LTS must have at least one state")
    if initial >= states:
        raise AutFormatError(number, f"initial state {initial} is not below {states}")
    return initial, count, states


def check_state_count(header: tuple[int, int, int], count: int, number: int) -> None:
    """Refuse a header whose state count the ``count`` transitions cannot justify."""
    limit = 2 * count + 1 + ISOLATED_LIMIT
    if header[2] > limit:
        raise AutFormatError(
            number,
            f"the header announces {header[2]} states, but {count} transitions use at "
            f"most {2 * count + 1} (and at most {ISOLATED_LIMIT} isolated states are "
            "accepted)",
        )


def parse_transition(line: str, number: int, n: int) -> tuple[int, str, int]:
    """``(source, label, target)`` of one stripped transition line (``i`` is ``tau``)."""
    if not (line.startswith("(") and line.endswith(")")):
        raise AutFormatError(number, f"expected '(source,\"label\",target)', got {line[:60]!r}")
    body = line[1:-1]
    first, last = body.find(","), body.rfind(",")
    if first < 0 or first == last:
        raise AutFormatError(number, f"expected three fields, got {line[:60]!r}")
    fields = (body[:first].strip(), body[first + 1 : last].strip(), body[last + 1 :].strip())
    if not all(f.isdigit() and f.isascii() for f in (fields[0], fields[2])):
        raise AutFormatError(number, f"state numbers must be integers, got {line[:60]!r}")
    if max(len(fields[0].lstrip("0")), len(fields[2].lstrip("0"))) > _MAX_DIGITS:
        raise AutFormatError(number, f"state number too large in {line[:60]!r}")
    s, t = int(fields[0]), int(fields[2])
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


def read_aut_lines(lines: Iterable[str]) -> LTS:
    """Read ``.aut`` text given as lines, one at a time (the reference reader)."""
    header: tuple[int, int, int] | None = None
    header_line = 0
    edges: list[tuple[int, str, int]] = []
    marks: dict[int, int] = {}
    count = 0
    last = 0
    for number, raw in enumerate(lines, start=1):
        last = number
        line = raw.removeprefix("\ufeff").strip() if number == 1 else raw.strip()
        if not line:
            continue
        if header is None:
            header = parse_header(line, number)
            header_line = number
            continue
        s, label, t = parse_transition(line, number, header[2])
        count += 1
        if label in RESERVED and s == t:
            new = OK if label == "ok" else ABORT
            if marks.get(s, new) != new:
                raise AutFormatError(number, f"state {s} is marked both ok and abort")
            marks[s] = new
        else:
            edges.append((s, label, t))
    if header is None:
        raise AutFormatError(max(last, 1), "empty file: no 'des' header")
    if count != header[1]:
        raise AutFormatError(
            last, f"the header announces {header[1]} transitions but the file has {count}"
        )
    check_state_count(header, count, header_line)
    status = [RUNNING] * header[2]
    for s, new in marks.items():
        status[s] = new
    return LTS.from_edges(header[2], edges, status=status, initial=header[0])
