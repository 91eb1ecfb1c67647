"""Files on the command line: reading inputs, and writing outputs safely.

Inputs are UTF-8 text; a byte-order mark at the start is accepted (and dropped), and a
file that is not UTF-8 is reported at the line and column of its first bad byte.

Outputs (``--aut``, ``--dot``, ``--svg``, ``--trace``, ``--timeline``, ...) all go
through :class:`Outputs`, which refuses, before any work is done:

* an output path that is one of the files the command reads (``rs lts p.rs -e NULL
  --aut p.rs`` would otherwise overwrite the program), also through a symbolic link;
* two output options naming the same file;
* a path whose folder does not exist, or that is a folder.

A symbolic link at an output path is replaced by the new file: the link's target is
never written.  An error while writing is one line, ``rs: error: cannot write ...``.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager

from ..errors import Diagnostic, RSError, Span, render_diagnostic

__all__ = ["BOM", "FileError", "Outputs", "decode_text", "read_text", "reading"]

BOM = "\ufeff"


class FileError(RSError):
    """A file cannot be read or written: ``message`` is what the user sees."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


def decode_text(data: bytes, name: str) -> str:
    """``data`` as UTF-8 text without a leading byte-order mark.

    Text that is not UTF-8 raises :class:`FileError` with the line and column (in
    characters) of the first bad byte, and the line with a caret under it.

    >>> decode_text(b"\\xef\\xbb\\xbfschema A", "a.rs")
    'schema A'
    >>> try:
    ...     decode_text(b"schema A\\nT = \\xff", "a.rs")
    ... except FileError as e:
    ...     print(e.message)
    a.rs:2:5: error: not UTF-8 text (invalid start byte 0xff)
        T = \ufffd
            ^
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line_start = data.rfind(b"\n", 0, e.start) + 1
        line = data.count(b"\n", 0, e.start) + 1
        col = len(data[line_start:e.start].decode("utf-8")) + 1
        line_end = data.find(b"\n", e.start)
        shown = data[line_start: None if line_end < 0 else line_end].decode(
            "utf-8", errors="replace")
        bad = " ".join(f"0x{b:02x}" for b in data[e.start:e.end])
        diag = Diagnostic("error", f"not UTF-8 text ({e.reason} {bad})",
                          Span(name, line, col, line, col + 1))
        lines = [""] * (line - 1) + [shown]
        raise FileError(render_diagnostic(diag, lines)) from None
    return text.removeprefix(BOM)


def read_text(path: str) -> str:
    """The text of ``path`` (``-``: standard input), decoded by :func:`decode_text`."""
    name = "<stdin>" if path == "-" else path
    if path == "-":
        stream = getattr(sys.stdin, "buffer", None)
        if stream is None:  # a text stream (tests replace sys.stdin with one)
            return sys.stdin.read().removeprefix(BOM)
        return decode_text(stream.read(), name)
    with reading(path), open(path, "rb") as f:
        data = f.read()
    return decode_text(data, name)


@contextmanager
def reading(path: str) -> Iterator[None]:
    """Read ``path`` inside this: a failure to read it is one line, not a traceback."""
    try:
        yield
    except FileNotFoundError:
        raise FileError(f"rs: error: cannot read {path}: no such file") from None
    except IsADirectoryError:
        raise FileError(f"rs: error: cannot read {path}: it is a directory") from None
    except OSError as e:
        raise FileError(f"rs: error: cannot read {path}: {e.strerror}") from None


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.realpath(a) == os.path.realpath(b)


class Outputs:
    """The output files of one command, checked together before the command runs.

    ``reads`` are the files the command reads; ``wanted`` maps an option (``--aut``)
    to its path (``None``: not given).  :meth:`write` then writes one of them.
    """

    def __init__(self, reads: Iterable[str], wanted: dict[str, str | None]) -> None:
        self.paths = {opt: p for opt, p in wanted.items() if p}
        reads = [r for r in reads if r and r != "-"]
        seen: dict[str, str] = {}
        for opt, path in self.paths.items():
            for r in reads:
                if os.path.exists(r) and os.path.lexists(path) and _same_file(path, r):
                    raise FileError(f"rs: error: {opt} {path}: that is {r}, which this "
                                    "command reads; choose another file")
            key = os.path.realpath(os.path.dirname(os.path.abspath(path)))
            key = os.path.join(key, os.path.basename(path))
            if key in seen:
                raise FileError(f"rs: error: {seen[key]} and {opt} name the same file "
                                f"{path}")
            seen[key] = opt
            folder = os.path.dirname(path) or "."
            if not os.path.isdir(folder):
                raise FileError(f"rs: error: {opt} {path}: no such folder {folder}")
            if os.path.isdir(path) and not os.path.islink(path):
                raise FileError(f"rs: error: {opt} {path}: it is a folder")

    def __contains__(self, option: str) -> bool:
        return option in self.paths

    def path(self, option: str) -> str:
        return self.paths[option]

    @contextmanager
    def target(self, option: str) -> Iterator[str]:
        """The path to write ``option``'s file to: a symbolic link there is removed
        first (its target is never written); an error while writing is one line."""
        path = self.paths[option]
        try:
            if os.path.islink(path):
                os.unlink(path)
            yield path
        except OSError as e:
            raise FileError(f"rs: error: cannot write {path}: "
                            f"{e.strerror or type(e).__name__}") from None

    def write(self, option: str, writer: Callable[[str], object]) -> str:
        """Call ``writer(path)`` for ``option``; returns the path written."""
        with self.target(option) as path:
            writer(path)
        return path

    def write_text(self, option: str, text: str) -> str:
        def put(path: str) -> None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        return self.write(option, put)
