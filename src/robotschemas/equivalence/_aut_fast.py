"""The vectorised ``.aut`` body reader.

The body is cut into chunks of :data:`CHUNK` lines.  A chunk of *regular* lines, each
``(S,"L",T)`` or ``(S,L,T)`` ending in ``\\n`` or ``\\r\\n``, with no blank or control
byte anywhere else, state numbers of 1 to 16 digits and no double quote inside a
quoted label (what mCRL2, CADP and :func:`~robotschemas.equivalence.aut.write_aut`
write), is read with a few numpy passes: 64-bit words read at arbitrary byte offsets
find the first non-digit after ``(`` and the last one before ``)``, numbers are
converted eight digits at a time (SWAR), labels are keyed by their bytes (a checked
hash past 7 bytes).  Any other chunk goes through the line reader
(:func:`~robotschemas.equivalence._aut_lines.parse_transition`, which finds and
reports every error), so an odd line costs only its chunk.

Examples
--------
>>> data = b'(0,"a",1)\\n(1,b,0)\\n(1,"ok",1)\\n'
>>> body = read_body(data, 0, len(data), 2, 2)
>>> body.src.tolist(), body.lab.tolist(), body.dst.tolist(), body.labels
([0, 1], [0, 1], [1, 0], ('a', 'b'))
>>> body.status.tolist(), body.transitions
([0, 1], 3)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from robotschemas.equivalence._aut_lines import AutFormatError, decode_line, parse_transition
from robotschemas.equivalence._common import IntArray
from robotschemas.semantics.lts import ABORT, OK, TAU

__all__ = ["CHUNK", "PAD", "Body", "Cut", "label_keys", "read_body"]

U64 = npt.NDArray[np.uint64]
BoolArray = npt.NDArray[np.bool_]
#: bytes that must follow the text in the buffer given to :func:`regular_body`
PAD = 24
#: lines per vectorised step (temporaries stay in the cache)
CHUNK = 1 << 15
_ZEROS = 0x3030303030303030
_LOW = np.uint64(0x0F0F0F0F0F0F0F0F)
#: masks[k]: the k lowest bytes of a word
_MASKS = np.array([(1 << (8 * k)) - 1 for k in range(8)] + [2**64 - 1], dtype=np.uint64)
#: fill[k]: ASCII '0' in the 8 - k lowest bytes (left padding of a k-digit number)
_FILL = np.array([_ZEROS >> (8 * k) if k < 8 else 0 for k in range(9)], dtype=np.uint64)


class Cut(NamedTuple):
    """The transitions of a body in file order; ``lab`` indexes ``texts``."""

    src: IntArray
    lab: IntArray
    dst: IntArray
    texts: list[bytes]


class Body(NamedTuple):
    """A whole body read: edges (labels numbered by first use) and end statuses."""

    src: IntArray
    lab: IntArray
    dst: IntArray
    labels: tuple[str, ...]
    status: npt.NDArray[np.int8]
    transitions: int


def read_body(data: bytes | bytearray, start: int, end: int, n: int, line0: int) -> Body:
    """Read the transition lines ``data[start:end]`` (line ``line0`` first) of an LTS
    of ``n`` states: regular chunks at once, the others line by line.

    Raises the error of the first bad line (:class:`AutFormatError`).
    """
    if len(data) < end + PAD:
        data = bytes(data[:end]) + bytes(PAD)
    raw = np.frombuffer(data, dtype=np.uint8)
    nl = np.flatnonzero(raw[start:end] == 10)
    nl += start
    if nl.shape[0] == 0 or nl[-1] != end - 1:
        nl = np.r_[nl, np.int64(end)]
    if end <= start:
        nl = nl[:0]
    words = np.ndarray(shape=(len(data) - 8,), dtype="<u8", buffer=raw, strides=(1,))
    status = np.zeros(n, dtype=np.int8)
    names: dict[str, int] = {}
    srcs: list[IntArray] = []
    labs: list[IntArray] = []
    dsts: list[IntArray] = []
    total = 0
    for a in range(0, nl.shape[0], CHUNK):
        b = min(a + CHUNK, nl.shape[0])
        first = int(nl[a - 1]) + 1 if a else start
        cut = _chunk(data, raw, words, nl[a:b], first)
        if cut is None:
            cut, lines = _by_lines(data, nl[a:b], first, line0 + a, n)
        else:
            lines = np.arange(line0 + a, line0 + b, dtype=np.int64)
        ids = np.asarray([_label_id(t, names, lines, cut.lab, j)
                          for j, t in enumerate(cut.texts)], dtype=np.int64)
        lab = ids[cut.lab] if ids.size else cut.lab
        _check_range(cut, lines, n)
        keep = _marks(cut.src, lab, cut.dst, lines, names, status)
        srcs.append(cut.src[keep])
        labs.append(lab[keep])
        dsts.append(cut.dst[keep])
        total += lines.shape[0]
    src, lab, dst = (np.concatenate(x) if x else np.zeros(0, dtype=np.int64)
                     for x in (srcs, labs, dsts))
    texts = list(names)
    used = np.full(len(texts), src.shape[0], dtype=np.int64)
    np.minimum.at(used, lab, np.arange(lab.shape[0], dtype=np.int64))
    order = [a for a in np.argsort(used, kind="stable").tolist() if used[a] < src.shape[0]]
    rank = np.zeros(len(texts), dtype=np.int64)
    rank[order] = np.arange(len(order), dtype=np.int64)
    return Body(src, rank[lab], dst, tuple(texts[a] for a in order), status, total)


def _label_id(raw: bytes, names: dict[str, int], lines: IntArray, lab: IntArray,
              j: int) -> int:
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        line = int(lines[int(np.flatnonzero(lab == j)[0])])
        raise AutFormatError(
            line, f"not UTF-8 text (byte 0x{raw[e.start]:02x} in a label)") from None
    if text == "i":
        text = TAU
    return names.setdefault(text, len(names))


def _check_range(cut: Cut, lines: IntArray, n: int) -> None:
    bad = np.flatnonzero((cut.src >= n) | (cut.dst >= n))
    if bad.size:
        i = int(bad[0])
        x = int(cut.src[i]) if cut.src[i] >= n else int(cut.dst[i])
        raise AutFormatError(int(lines[i]), f"state {x} is out of range 0..{n - 1}")


def _marks(src: IntArray, lab: IntArray, dst: IntArray, lines: IntArray,
           names: dict[str, int], status: npt.NDArray[np.int8]) -> BoolArray:
    """Record the ``ok``/``abort`` self-loops in ``status``; the other lines' mask."""
    code = np.zeros(len(names) + 1, dtype=np.int8)
    for word, value in (("ok", OK), ("abort", ABORT)):
        if word in names:
            code[names[word]] = value
    if not code.any():
        return np.ones(src.shape[0], dtype=np.bool_)
    is_mark = (code[lab] > 0) & (src == dst)
    ms, mv = src[is_mark], code[lab[is_mark]]
    if ms.size:
        before = status[ms]
        _, firsts, inv = np.unique(ms, return_index=True, return_inverse=True)
        own = mv[firsts][inv.reshape(-1)]
        clash = ((before != 0) & (before != mv)) | (mv != own)
        if clash.any():
            i = int(np.flatnonzero(clash)[0])
            raise AutFormatError(int(lines[is_mark][i]),
                                 f"state {int(ms[i])} is marked both ok and abort")
        status[ms] = mv
    keep: BoolArray = ~is_mark
    return keep


def _by_lines(data: bytes | bytearray, nl: IntArray, first: int, line0: int,
              n: int) -> tuple[Cut, IntArray]:
    """The line reader on the lines ending at ``nl`` (blank lines skipped)."""
    starts = [first, *(nl[:-1] + 1).tolist()]
    trip: list[tuple[int, str, int]] = []
    lines: list[int] = []
    for k, (a, b) in enumerate(zip(starts, nl.tolist(), strict=True)):
        number = line0 + k
        text = decode_line(bytes(data[a:b]), number)
        if text:
            trip.append(parse_transition(text, number, n))
            lines.append(number)
    texts: dict[str, int] = {}
    lab = [texts.setdefault(a, len(texts)) for _, a, _ in trip]
    cut = Cut(np.asarray([s for s, _, _ in trip], dtype=np.int64),
              np.asarray(lab, dtype=np.int64),
              np.asarray([t for _, _, t in trip], dtype=np.int64),
              [t.encode("utf-8") for t in texts])
    return cut, np.asarray(lines, dtype=np.int64)


def _chunk(data: bytes | bytearray, raw: npt.NDArray[np.uint8], words: U64, nl: IntArray,
           first: int) -> Cut | None:
    """The regular lines ending at ``nl`` (the first starts at ``first``), or None."""
    bs = np.empty_like(nl)
    bs[0] = first
    bs[1:] = nl[:-1] + 1
    cr = raw[nl - 1] == 13
    be = nl - cr  # one past the ')'
    if np.any(be - bs < 5) or np.any(raw[bs] != 40) or np.any(raw[be - 1] != 41):
        return None
    span = raw[first:int(nl[-1])]
    if int(np.count_nonzero(span <= 32)) != nl.shape[0] - 1 + int(np.count_nonzero(cr)):
        return None  # a blank or control byte inside a line
    s_len = _first_non_digit(words, bs + 1)
    t_len = _last_non_digit(words, be - 2)
    if np.any(s_len <= 0) or np.any(t_len <= 0):
        return None
    c1 = bs + 1 + s_len
    c2 = be - 2 - t_len
    if np.any(c2 <= c1) or np.any(raw[c1] != 44) or np.any(raw[c2] != 44):
        return None
    quoted = (raw[c1 + 1] == 34) & (raw[c2 - 1] == 34) & (c2 - c1 >= 4)
    if int(np.count_nonzero(span == 34)) != 2 * int(np.count_nonzero(quoted)):
        return None  # a quote inside a label, or a half-quoted one
    lo = c1 + 1 + quoted
    hi = c2 - quoted
    if np.any((hi <= lo) | (raw[lo] >= 127) | (raw[hi - 1] >= 127)):
        return None  # empty, or edges that str.strip might take (the line reader decides)
    keys = label_keys(words, lo, hi)
    lab, reps = _intern(keys)
    long = np.flatnonzero(hi - lo > 7)
    if long.size and not _same_bytes(raw, lo[long], hi[long], lo[reps[lab[long]]]):
        return None  # two long labels with one hash: the line reader keys them by text
    texts = [bytes(data[int(lo[r]):int(hi[r])]) for r in reps.tolist()]
    return Cut(_number(words, bs + 1, s_len), lab, _number(words, c2 + 1, t_len), texts)


def _same_bytes(buf: npt.NDArray[np.uint8], lo: IntArray, hi: IntArray,
                other: IntArray) -> bool:
    """Whether ``buf[lo:hi]`` equals ``buf[other:other+hi-lo]`` for every row."""
    length = hi - lo
    for k in range(int(length.max()) if length.size else 0):
        take = k < length
        if np.any(buf[np.where(take, lo + k, 0)] != buf[np.where(take, other + k, 0)]):
            return False
    return True


def _first_non_digit(words: U64, at: IntArray) -> IntArray:
    """Digits before the first non-digit byte at ``at`` (0..16, -1 if more than 16)."""
    nd = _non_digit_bits(words[at])
    low = np.maximum(nd & (~nd + np.uint64(1)), np.uint64(1))  # the lowest set bit
    out = np.log2(low.astype(np.float64)).astype(np.int64) >> 3
    more = np.flatnonzero(nd == 0)
    if more.size:
        out[more] = -1
        nd = _non_digit_bits(words[at[more] + 8])
        low = nd & (~nd + np.uint64(1))
        has = nd != 0
        out[more[has]] = 8 + (np.log2(low[has].astype(np.float64)).astype(np.int64) >> 3)
    return out


def _last_non_digit(words: U64, last: IntArray) -> IntArray:
    """Digits after the last non-digit byte at or before ``last`` (-1 if over 16)."""
    nd = _non_digit_bits(words[last - 7])
    out = 7 - (np.log2(np.maximum(nd, np.uint64(1)).astype(np.float64)).astype(np.int64) >> 3)
    more = np.flatnonzero(nd == 0)
    if more.size:
        out[more] = -1
        nd = _non_digit_bits(words[np.maximum(last[more] - 15, 0)])
        has = nd != 0
        out[more[has]] = 15 - (np.log2(nd[has].astype(np.float64)).astype(np.int64) >> 3)
    return out


def _non_digit_bits(w: U64) -> U64:
    """The high bit of every byte of ``w`` that is not an ASCII digit."""
    high = np.uint64(0x8080808080808080)
    with np.errstate(over="ignore"):
        below = (w | high) - np.uint64(_ZEROS)   # high bit clear where byte < '0'
        above = (w & ~high) + np.uint64(0x4646464646464646)  # high bit set where > '9'
    return ((~below) | above | w) & high


def _number(words: U64, at: IntArray, length: IntArray) -> IntArray:
    """The numbers of ``length`` (1..16) ASCII digits at ``at``."""
    low_len = np.minimum(length, 8)
    value = _eight(words[at + length - low_len], low_len)
    long = length > 8
    if np.any(long):
        k = length[long] - 8
        value[long] += _eight(words[at[long]], k) * 100_000_000
    return value


def _eight(w: U64, k: IntArray) -> IntArray:
    """The k-digit numbers (k in 1..8) held by the k low bytes of ``w``."""
    w = w & _MASKS[k]
    w = (w << ((8 - k) * 8).astype(np.uint64)) | _FILL[k]
    with np.errstate(over="ignore"):
        w = w - np.uint64(_ZEROS)
        w = ((w & _LOW) * np.uint64(2561)) >> np.uint64(8)
        w = ((w & np.uint64(0x00FF00FF00FF00FF)) * np.uint64(6553601)) >> np.uint64(16)
        w = ((w & np.uint64(0x0000FFFF0000FFFF)) * np.uint64(42949672960001)) >> np.uint64(32)
    return w.astype(np.int64)


def label_keys(words: U64, lo: IntArray, hi: IntArray) -> U64:
    """A 64-bit key per label (bytes ``lo:hi`` under ``words``).

    The key is the label's bytes and length up to 7 bytes, else a hash with the top bit.

    Keys of labels of at most 7 bytes are exact; equal hashes of longer ones must be
    checked (see :func:`_intern`).
    """
    length = hi - lo
    short = length <= 7
    key = (words[lo] & _MASKS[np.minimum(length, 8)]) | (
        np.minimum(length, 7).astype(np.uint64) << np.uint64(56))
    long = np.flatnonzero(~short)
    if long.size:
        h = np.zeros(long.shape[0], dtype=np.uint64)
        ln = length[long]
        with np.errstate(over="ignore"):
            for k in range(0, int(ln.max()), 8):
                take = k < ln
                part = words[np.where(take, lo[long] + k, 0)] & _MASKS[np.clip(ln - k, 0, 8)]
                h = (h ^ part) * np.uint64(0x9E3779B97F4A7C15)
                h ^= h >> np.uint64(29)
            h ^= ln.astype(np.uint64) * np.uint64(0xBF58476D1CE4E5B9)
        key[long] = h | np.uint64(1 << 63)
    out: U64 = key
    return out


def _intern(keys: U64) -> tuple[IntArray, IntArray]:
    """Label ids (0..d-1) and one representative line per id, from the keys.

    Distinct keys go to 2^16 buckets; when no two distinct keys share a bucket (checked)
    this is a few linear passes, else a sort.
    """
    bucket = ((keys * np.uint64(0x9E3779B97F4A7C15)) >> np.uint64(48)).astype(np.int64)
    table = np.zeros(1 << 16, dtype=np.int64)
    table[bucket] = np.arange(keys.shape[0], dtype=np.int64)
    rep = table[bucket]
    if np.array_equal(keys[rep], keys):
        used = np.flatnonzero(np.bincount(bucket, minlength=1 << 16))
        ids = np.zeros(1 << 16, dtype=np.int64)
        ids[used] = np.arange(used.shape[0], dtype=np.int64)
        return ids[bucket], table[used]
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return inverse.reshape(-1).astype(np.int64), first.astype(np.int64)
