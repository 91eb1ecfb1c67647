"""The vectorised ``.aut`` writer: transition lines made with numpy, a chunk at a time.

Every line is ``(S,"L",T)\\n``; the decimal digits of the state numbers are computed
for a whole chunk of lines at once and scattered, with the quoted labels, into one byte
buffer per chunk.  :func:`aut_chunks` yields those buffers (the header first).

Examples
--------
>>> import numpy as np
>>> out = b"".join(aut_chunks(0, 3, np.array([0, 12]), np.array([1, 0]),
...                           np.array([2, 0]), ("a", "tau?1")))
>>> print(out.decode(), end="")
des (0, 2, 3)
(0,"tau?1",2)
(12,"a",0)
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np
import numpy.typing as npt

from robotschemas.equivalence._accel import native
from robotschemas.equivalence._common import IntArray, gather_ranges

__all__ = ["CHUNK", "aut_chunks"]

#: lines per buffer
CHUNK = 1 << 16
_POW10 = np.array([10**k for k in range(19)], dtype=np.int64)


def _digits(values: IntArray) -> IntArray:
    """The number of decimal digits of each value (0 has one)."""
    return np.searchsorted(_POW10, values, side="right").clip(min=1).astype(np.int64)


def _put_numbers(buf: npt.NDArray[np.uint8], at: IntArray, values: IntArray,
                 length: IntArray) -> None:
    """Write ``values`` in decimal into ``buf`` at ``at`` (``length`` digits each)."""
    rest = values.copy()
    last = at + length - 1
    for k in range(int(length.max()) if length.size else 0):
        live = k < length
        buf[last[live] - k] = (rest[live] % 10 + 48).astype(np.uint8)
        rest //= 10


def aut_chunks(initial: int, states: int, src: IntArray, lab: IntArray, dst: IntArray,
               labels: Sequence[str]) -> Iterator[bytes]:
    """The ``.aut`` text of the transitions ``src, lab, dst`` as UTF-8 byte chunks."""
    m = int(src.shape[0])
    yield f"des ({initial}, {m}, {states})\n".encode()
    quoted = [f'"{a}"'.encode() for a in labels]
    table = np.frombuffer(b"".join(quoted) or b" ", dtype=np.uint8)
    lab_len = np.array([len(q) for q in quoted], dtype=np.int64)
    lab_start = np.concatenate([[0], np.cumsum(lab_len)[:-1]]).astype(np.int64)
    core = native()
    if core is not None and m:
        offsets = np.concatenate([lab_start, [int(lab_len.sum())]]).astype(np.int64)
        for lo in range(0, m, CHUNK):
            s, a, t = (np.ascontiguousarray(x[lo:lo + CHUNK], dtype=np.int64)
                       for x in (src, lab, dst))
            yield core.aut_lines(s, a, t, table, offsets)
        return
    for lo in range(0, m, CHUNK):
        s, a, t = src[lo:lo + CHUNK], lab[lo:lo + CHUNK], dst[lo:lo + CHUNK]
        ls, lt, ll = _digits(s), _digits(t), lab_len[a]
        size = ls + ll + lt + 5  # ( , , ) \n
        end = np.cumsum(size)
        start = end - size
        buf = np.empty(int(end[-1]), dtype=np.uint8)
        buf[start] = 40
        _put_numbers(buf, start + 1, s, ls)
        comma1 = start + 1 + ls
        buf[comma1] = 44
        pos, row = gather_ranges(comma1 + 1, ll)
        src_pos, _ = gather_ranges(lab_start[a], ll)
        buf[pos] = table[src_pos]
        comma2 = comma1 + 1 + ll
        buf[comma2] = 44
        _put_numbers(buf, comma2 + 1, t, lt)
        buf[end - 2] = 41
        buf[end - 1] = 10
        del row
        yield buf.tobytes()
