"""Shared helpers of the equivalence package: argument checks and partition utilities.

A *partition* of the states of an LTS is an ``int64`` array ``blocks`` with one block id
per state.  Functions of this package return partitions in *canonical* form: block ids
are ``0..k-1`` numbered in order of their smallest member, so two partitions are equal
exactly when their arrays are equal.

Examples
--------
>>> canonical(np.array([7, 3, 7, 9]))
array([0, 1, 0, 2])
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING, TAU

from ..errors import RSTypeError, RSValueError

IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

EQUIVALENCES = ("strong", "branching", "trace")
#: names of the status predicates; with ``ignore_status`` ok and abort are both "ended"
STATUS_ATOMS = ("running", "ok", "abort", "ended")
#: pseudo-actions that end a trace (``ended`` is the merged one under ``ignore_status``)
END_ACTIONS = ("ok", "abort", "ended")


def check_lts(value: Any, name: str = "lts") -> LTS:
    """Return ``value`` if it is a well-formed :class:`LTS`, else raise naming ``name``."""
    if not isinstance(value, LTS):
        raise RSTypeError(f"{name} must be an LTS, not {type(value).__name__}")
    n = value.num_states
    if n == 0:
        raise RSValueError(f"{name} has no states")
    if not 0 <= value.initial < n:
        raise RSValueError(f"{name}.initial = {value.initial} is not a state (0..{n - 1})")
    m = value.src.shape[0]
    if value.lab.shape[0] != m or value.dst.shape[0] != m:
        raise RSValueError(f"{name}: src, lab and dst have different lengths")
    if m:
        if int(value.src.min()) < 0 or int(value.src.max()) >= n:
            raise RSValueError(f"{name}.src has a state id outside 0..{n - 1}")
        if int(value.dst.min()) < 0 or int(value.dst.max()) >= n:
            raise RSValueError(f"{name}.dst has a state id outside 0..{n - 1}")
        if int(value.lab.min()) < 0 or int(value.lab.max()) >= len(value.labels):
            raise RSValueError(f"{name}.lab has a label id outside 0..{len(value.labels) - 1}")
    if n and (int(value.status.min()) < RUNNING or int(value.status.max()) > ABORT):
        raise RSValueError(f"{name}.status must hold only RUNNING, OK or ABORT")
    return value


def check_equivalence(value: Any, name: str = "equivalence") -> str:
    if value not in EQUIVALENCES:
        raise RSValueError(f"{name} must be one of {', '.join(EQUIVALENCES)}, not {value!r}")
    return str(value)


def check_bool(value: Any, name: str) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise RSTypeError(f"{name} must be a bool, not {type(value).__name__}")
    return bool(value)


def status_classes(lts: LTS, ignore_status: bool) -> IntArray:
    """The initial partition: one block per status (ok and abort merged if asked).

    Examples
    --------
    >>> lts = LTS.from_edges(3, [], status=[OK, RUNNING, ABORT])
    >>> status_classes(lts, False).tolist(), status_classes(lts, True).tolist()
    ([0, 1, 2], [0, 1, 0])
    """
    stat = lts.status.astype(np.int64)
    if ignore_status:
        stat = np.where(stat == ABORT, OK, stat)
    return canonical(stat)


def status_atom(status: int, ignore_status: bool) -> str:
    """The name of the status predicate that holds in a state of this status."""
    if status == RUNNING:
        return "running"
    if ignore_status:
        return "ended"
    return "ok" if status == OK else "abort"


def canonical(blocks: npt.ArrayLike) -> IntArray:
    """Renumber a partition so block ids follow the order of their smallest member."""
    arr = np.asarray(blocks).reshape(-1)
    if arr.size == 0:
        return np.zeros(0, dtype=np.int64)
    order = np.argsort(arr, kind="stable")
    ordered = arr[order]
    new = np.r_[True, ordered[1:] != ordered[:-1]]
    group = np.cumsum(new) - 1
    first = order[new]  # smallest member of each group (the sort is stable)
    rank = np.empty(first.shape[0], dtype=np.int64)
    rank[np.argsort(first, kind="stable")] = np.arange(first.shape[0], dtype=np.int64)
    out = np.empty(arr.shape[0], dtype=np.int64)
    out[order] = rank[group]
    return out


def unique(values: IntArray) -> IntArray:
    """Sorted distinct values (by sorting; faster than ``np.unique`` on big inputs)."""
    ordered = np.sort(values)
    if ordered.size == 0:
        return ordered
    return ordered[np.r_[True, ordered[1:] != ordered[:-1]]]


def members(values: IntArray, n: int) -> IntArray:
    """Sorted distinct values of ``values``, all in ``range(n)``, by marking."""
    mark = np.zeros(n, dtype=np.bool_)
    mark[values] = True
    return np.flatnonzero(mark)


def unique_triples(s: IntArray, a: IntArray, t: IntArray, n: int, labels: int) -> IntArray:
    """Distinct rows ``(s, a, t)`` (states below ``n``, labels below ``labels``)."""
    if s.size == 0:
        return np.zeros((0, 3), dtype=np.int64)
    labels = max(1, labels)
    if n * n * labels < 2**62:
        key = unique((s * labels + a) * n + t)
        return np.stack([key // (labels * n), (key // n) % labels, key % n], axis=1)
    return np.unique(np.stack([s, a, t], axis=1), axis=0)


def tau_id(lts: LTS) -> int:
    """The label id of ``tau`` in ``lts``, or -1."""
    return lts.label_id(TAU)


def csr(keys: IntArray, n: int) -> tuple[IntArray, IntArray]:
    """Group indices ``0..len(keys)-1`` by key: returns ``(order, offsets)``.

    The indices with key ``k`` are ``order[offsets[k]:offsets[k+1]]``.
    """
    order = np.argsort(keys, kind="stable").astype(np.int64)
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(keys, minlength=n), out=offsets[1:])
    return order, offsets


def gather_ranges(starts: IntArray, lengths: IntArray) -> tuple[IntArray, IntArray]:
    """Concatenate ``range(starts[i], starts[i]+lengths[i])`` for all ``i``.

    Returns the positions and, for each position, the index ``i`` it came from.

    Examples
    --------
    >>> pos, seg = gather_ranges(np.array([5, 0]), np.array([2, 3]))
    >>> pos.tolist(), seg.tolist()
    ([5, 6, 0, 1, 2], [0, 0, 1, 1, 1])
    """
    total = int(lengths.sum())
    seg = np.repeat(np.arange(lengths.shape[0], dtype=np.int64), lengths)
    if total == 0:
        return np.zeros(0, dtype=np.int64), seg
    ends = np.cumsum(lengths)
    shift = np.repeat(starts - (ends - lengths), lengths)
    return np.arange(total, dtype=np.int64) + shift, seg


def reachable(lts: LTS) -> BoolArray:
    """Which states are reachable from the initial state."""
    n = lts.num_states
    order, offsets = csr(lts.src, n)
    dst = lts.dst[order]
    seen = np.zeros(n, dtype=np.bool_)
    seen[lts.initial] = True
    frontier = np.array([lts.initial], dtype=np.int64)
    while frontier.size:
        pos, _ = gather_ranges(offsets[frontier], offsets[frontier + 1] - offsets[frontier])
        nxt = members(dst[pos], n)
        nxt = nxt[~seen[nxt]]
        seen[nxt] = True
        frontier = nxt
    return seen


def restrict(lts: LTS, keep: BoolArray) -> LTS:
    """The sub-LTS on the states with ``keep`` true (renumbered in order; initial kept)."""
    new_id = np.cumsum(keep, dtype=np.int64) - 1
    mask = keep[lts.src] & keep[lts.dst]
    names = tuple(n for n, k in zip(lts.state_names, keep.tolist(), strict=False) if k)
    return LTS(
        labels=lts.labels,
        initial=int(new_id[lts.initial]),
        status=lts.status[keep].copy(),
        src=new_id[lts.src[mask]],
        lab=lts.lab[mask].copy(),
        dst=new_id[lts.dst[mask]],
        complete=lts.complete,
        state_names=names if len(lts.state_names) == lts.num_states else (),
    )


def disjoint_union(lts1: LTS, lts2: LTS) -> tuple[LTS, int]:
    """Put two LTSs side by side; returns the union and the offset of ``lts2``'s states.

    Labels are merged by text.  The union's initial state is ``lts1``'s.

    Examples
    --------
    >>> a = LTS.from_edges(2, [(0, "a", 1)])
    >>> b = LTS.from_edges(2, [(0, "b", 1), (1, "a", 0)])
    >>> u, off = disjoint_union(a, b)
    >>> off, sorted(u.transitions())
    (2, [(0, 'a', 1), (2, 'b', 3), (3, 'a', 2)])
    """
    check_lts(lts1, "lts1")
    check_lts(lts2, "lts2")
    labels = list(lts1.labels)
    index = {t: i for i, t in enumerate(labels)}
    remap = np.empty(len(lts2.labels), dtype=np.int64)
    for i, text in enumerate(lts2.labels):
        if text not in index:
            index[text] = len(labels)
            labels.append(text)
        remap[i] = index[text]
    off = lts1.num_states
    union = LTS(
        labels=tuple(labels),
        initial=lts1.initial,
        status=np.concatenate([lts1.status, lts2.status]).astype(np.int8),
        src=np.concatenate([lts1.src, lts2.src + off]).astype(np.int64),
        lab=np.concatenate([lts1.lab, remap[lts2.lab]]).astype(np.int64),
        dst=np.concatenate([lts1.dst, lts2.dst + off]).astype(np.int64),
        complete=lts1.complete and lts2.complete,
    )
    return union, off


def quote_label(text: str) -> str:
    """Write a label for formula text: bare unless it has special characters."""
    if text and not any(c in text for c in '<>"\\ \t\n()&,') and text not in ("true", "false"):
        return text
    out = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{out}"'


__all__ = ["EQUIVALENCES", "TAU", "canonical", "disjoint_union", "status_classes"]
