"""Reading and writing the Aldebaran ``.aut`` format (CADP, mCRL2).

The format is a header line ``des (initial, number_of_transitions, number_of_states)``
followed by one line ``(source,"label",target)`` per transition.  Statuses have no
place in the format, so an ended state is written with a self-loop labelled ``ok`` or
``abort``; on reading, such self-loops become statuses again and are removed.  On input
labels may also be unquoted, and ``i`` (the CADP name) is read as ``tau``.

The reader is vectorised: the lines of the usual shape (``(12,"a?1",7)`` or
``(12,a,7)``, no blanks) are cut and converted with a few numpy passes over the bytes of
the whole file; every other line (blanks inside, odd quoting, an error) goes through
the line reader of :mod:`robotschemas.equivalence._aut_lines`, which is also the
reference the tests hold this one to.  The header's counts are claims checked against
the body, never sizes to allocate.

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

import io
import os
from typing import IO, Any

import numpy as np

from robotschemas.equivalence._aut_fast import PAD, read_body
from robotschemas.equivalence._aut_lines import (
    RESERVED,
    AutFormatError,
    check_state_count,
    decode_line,
    parse_header,
)
from robotschemas.equivalence._aut_write import aut_chunks
from robotschemas.equivalence._common import check_lts
from robotschemas.semantics.lts import LTS, RUNNING

from ..errors import RSTypeError, RSValueError

__all__ = ["AutFormatError", "read_aut", "read_aut_bytes", "write_aut"]

_BOM = b"\xef\xbb\xbf"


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
            raise RSValueError(f"lts label {text!r} cannot be written in .aut format")
        if text in RESERVED:
            raise RSValueError(f"lts label {text!r} is reserved for end statuses in .aut files")
    ended = np.flatnonzero(lts.status != RUNNING)
    labels = (*lts.labels, "ok", "abort")
    src = np.concatenate([lts.src, ended]).astype(np.int64)
    lab = np.concatenate([lts.lab, len(lts.labels) - 1 + lts.status[ended]]).astype(np.int64)
    dst = np.concatenate([lts.dst, ended]).astype(np.int64)
    chunks = aut_chunks(lts.initial, lts.num_states, src, lab, dst, labels)
    if isinstance(path_or_file, str | os.PathLike):
        with open(path_or_file, "wb") as fh:
            for chunk in chunks:
                fh.write(chunk)
    elif hasattr(path_or_file, "write"):
        binary = isinstance(path_or_file, io.BufferedIOBase | io.RawIOBase) or \
            "b" in getattr(path_or_file, "mode", "")
        for chunk in chunks:
            path_or_file.write(chunk if binary else chunk.decode("utf-8"))  # type: ignore[arg-type]
    else:
        raise RSTypeError(
            f"path_or_file must be a path or a text file, not {type(path_or_file).__name__}"
        )


def read_aut(path_or_file: str | os.PathLike[str] | IO[str] | IO[bytes] | Any) -> LTS:
    """Read an ``.aut`` file from a path or an open (text or binary) file.

    Lines end in ``\\n`` or ``\\r\\n``; a UTF-8 byte-order mark at the start is skipped.

    Raises
    ------
    AutFormatError
        With the line number, for a bad header, a bad transition line, a state number
        out of range, a wrong transition count, more states than the transitions can
        justify (see :data:`~robotschemas.equivalence._aut_lines.ISOLATED_LIMIT`),
        conflicting end statuses or text that is not UTF-8.
    """
    if isinstance(path_or_file, str | os.PathLike):
        with open(path_or_file, "rb") as fh:
            size = os.fstat(fh.fileno()).st_size
            data = bytearray(size + PAD)  # read in place, with room for word reads
            got = fh.readinto(memoryview(data)[:size])
        return read_aut_bytes(data, got)
    if hasattr(path_or_file, "read"):
        raw = path_or_file.read()
        text = raw.encode("utf-8", "surrogateescape") if isinstance(raw, str) else bytes(raw)
        return read_aut_bytes(text)
    raise RSTypeError(
        f"path_or_file must be a path or a text file, not {type(path_or_file).__name__}"
    )


def read_aut_bytes(data: bytes | bytearray, size: int | None = None) -> LTS:
    """Read the ``.aut`` text ``data[:size]`` (UTF-8 bytes; what follows is ignored)."""
    end = len(data) if size is None else size
    view = memoryview(data)[:end]
    at = 3 if bytes(view[:3]) == _BOM else 0
    lines = data.count(b"\n", 0, end) + (end > 0 and data[end - 1] != 10)
    number = 1
    while True:
        cut = data.find(b"\n", at, end) if at < end else -1
        stop = end if cut < 0 else cut
        text = decode_line(bytes(view[at:stop]), number)
        if text:
            header = parse_header(text, number)
            break
        if stop >= end:
            raise AutFormatError(max(lines, 1), "empty file: no 'des' header")
        at, number = stop + 1, number + 1
    start = min(stop + 1, end)
    last = end
    while last > start and data[last - 1] in b" \t\r\n\x0b\x0c":
        last -= 1  # trailing blank lines and spaces are no transitions
    upper = data.count(b"\n", start, last) + 1 if last > start else 0
    check_state_count(header, upper, number)  # before allocating one status per state
    body = read_body(data, start, last, header[2], number + 1)
    if body.transitions != header[1]:
        raise AutFormatError(lines, f"the header announces {header[1]} transitions but the "
                             f"file has {body.transitions}")
    check_state_count(header, body.transitions, number)
    return LTS(body.labels, header[0], body.status, body.src, body.lab, body.dst)
