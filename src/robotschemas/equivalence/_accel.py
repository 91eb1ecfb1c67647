"""Which implementation runs: the native core or the Python and numpy code it mirrors.

The native core (``robotschemas.equivalence._native``, C sources in ``csrc/``) is built
by ``pip install`` (so by ``make``) when a C compiler and the Python headers are there.
It holds C ports of the hot loops of this package: Paige–Tarjan (``partition``),
Groote–Wijs (``groote_wijs``), the strongly connected components of the ``tau``-graph
(``branching``), reachability (``_common``) and the ``.aut`` line writer
(``_aut_write``).  Every caller keeps its own implementation: it runs
when the core is missing, when the environment variable ``RS_NATIVE=0`` is set, or
inside :func:`pure_python` (which the tests use to run the same suite on both and to
compare them).

Examples
--------
>>> with pure_python():
...     native() is None
True
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Protocol, cast

__all__ = ["NativeCore", "available", "native", "pure_python"]


class NativeCore(Protocol):
    """The functions of the native core (see ``csrc/module.c`` for their contracts).

    Arrays are C-contiguous numpy arrays: int64 for states, labels and blocks, one byte
    per flag; results go into the arrays passed last.
    """

    def reachable(self, initial: int, src: Any, dst: Any, seen: Any) -> None: ...

    def sccs(self, src: Any, dst: Any, comp: Any) -> None: ...

    def paige_tarjan(self, labels: int, src: Any, lab: Any, dst: Any, start: Any,
                     out: Any) -> None: ...

    def groote_wijs(self, src: Any, dst: Any, candidate: Any, initial: Any,
                    out: Any) -> int: ...

    def aut_lines(self, src: Any, lab: Any, dst: Any, table: Any, offsets: Any) -> bytes: ...


def _load() -> NativeCore | None:
    if os.environ.get("RS_NATIVE", "") == "0":
        return None
    try:
        import robotschemas.equivalence._native as core  # type: ignore[import-not-found]
    except ImportError:
        return None
    return cast(NativeCore, core)


_CORE = _load()
#: the switch :func:`pure_python` turns off (a list, so that no ``global`` is needed)
_ON = [True]


def available() -> bool:
    """Whether the native core is built and not disabled by ``RS_NATIVE=0``."""
    return _CORE is not None


def native() -> NativeCore | None:
    """The native core, or None when the Python code is to run."""
    return _CORE if _ON[0] else None


@contextmanager
def pure_python() -> Iterator[None]:
    """Run the Python and numpy implementations inside the ``with`` block."""
    before = _ON[0]
    _ON[0] = False
    try:
        yield
    finally:
        _ON[0] = before
