"""Python's recursion limit while robotschemas works on a plan.

Starting a term nests calls: a chain of 1,000 plain definitions (``A0 = A1``, ...,
``A999 = OUT[x, 1]``) starts 1,000 instances inside one another, in the analyser and
in the kernel alike, and the zero-time limit allows 1,000 recursive starts in one step
(``semantics.rules.MAX_ZERO_TIME_STARTS``).  Python's default limit (1,000 frames) is
too small for that, so the engines raise it while they run, to
:data:`RECURSION_LIMIT`.  The limit stays well below what the C stack holds (hashing a
state nests in C, not in Python frames).

>>> import sys
>>> with deep_recursion():
...     sys.getrecursionlimit() >= RECURSION_LIMIT
True
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["RECURSION_LIMIT", "deep_recursion"]

RECURSION_LIMIT = 30_000


@contextmanager
def deep_recursion() -> Iterator[None]:
    """Raise the recursion limit to :data:`RECURSION_LIMIT` for the block."""
    old = sys.getrecursionlimit()
    if old >= RECURSION_LIMIT:
        yield
        return
    sys.setrecursionlimit(RECURSION_LIMIT)
    try:
        yield
    finally:
        sys.setrecursionlimit(old)
