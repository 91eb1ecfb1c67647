"""Strong bisimulation in O(m log n): Paige–Tarjan with labels (Fernandez).

The algorithm keeps two partitions of the states: the *blocks* ``Q`` (the answer being
refined) and the *compound blocks* ``X`` (unions of blocks; ``Q`` is always stable with
respect to every compound block and every label).  While some compound block ``S``
holds two or more blocks, take the smaller ``B`` of two of them (so ``|B| <= |S|/2``),
make ``B`` a compound block of its own and split every block three ways, per label
``a``: states with ``a``-moves into ``B`` only, into both ``B`` and ``S \\ B``, and the
rest.  Telling "both" from "``B`` only" costs O(1) per state thanks to a counter
``count(s, a, S)`` shared by all ``a``-transitions from ``s`` into ``S`` (Paige & Tarjan
1987, "Three partition refinement algorithms"; labels as in Fernandez 1990).  Each
state is in a processed ``B`` at most ``log2 n`` times, so the whole run costs
``O(m log n + n)`` time and ``O(m + n)`` memory.  Blocks are kept as a refinable
partition in the style of Valmari & Lehtinen (2008): one array of states in which every
block is a contiguous slice, marked states moved to the front of their slice.

The native core (:mod:`._accel`) runs a C port of :func:`refine_from`, step for step;
the Python code over lists is the fallback and the reference the tests hold it to.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(4, [(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "b", 3)])
>>> paige_tarjan(lts).tolist()
[0, 1, 1, 2]
"""

from __future__ import annotations

import numpy as np

from robotschemas.equivalence._accel import native
from robotschemas.equivalence._common import (
    IntArray,
    canonical,
    check_bool,
    check_lts,
    status_classes,
)
from robotschemas.semantics.lts import LTS

__all__ = ["paige_tarjan", "refine_from"]


class _Blocks:
    """A refinable partition of ``0..n-1`` with marking (Valmari–Lehtinen style)."""

    def __init__(self, initial: IntArray) -> None:
        order = np.argsort(initial, kind="stable")
        counts = np.bincount(initial)
        ends = np.cumsum(counts)
        self.elems: list[int] = order.tolist()
        self.loc: list[int] = [0] * len(self.elems)
        for i, s in enumerate(self.elems):
            self.loc[s] = i
        self.blk: list[int] = initial.tolist()
        self.first: list[int] = (ends - counts).tolist()
        self.end: list[int] = ends.tolist()
        self.marked: list[int] = [0] * len(counts)
        self.touched: list[int] = []

    def __len__(self) -> int:
        return len(self.first)

    def size(self, b: int) -> int:
        return self.end[b] - self.first[b]

    def mark(self, s: int) -> None:
        b = self.blk[s]
        i = self.loc[s]
        j = self.first[b] + self.marked[b]
        if i < j:  # already marked
            return
        elems, loc = self.elems, self.loc
        other = elems[j]
        elems[i] = other
        loc[other] = i
        elems[j] = s
        loc[s] = j
        if self.marked[b] == 0:
            self.touched.append(b)
        self.marked[b] += 1

    def split(self) -> list[tuple[int, int]]:
        """Split every touched block into marked and unmarked parts.

        The smaller part gets a new block id.  Returns ``(old, new)`` pairs.
        """
        made: list[tuple[int, int]] = []
        first, end, marked, blk, elems = self.first, self.end, self.marked, self.blk, self.elems
        for b in self.touched:
            k = marked[b]
            marked[b] = 0
            lo, hi = first[b], end[b]
            if k == hi - lo:
                continue
            z = len(first)
            if k <= hi - lo - k:
                first.append(lo)
                end.append(lo + k)
                first[b] = lo + k
            else:
                first.append(lo + k)
                end.append(hi)
                end[b] = lo + k
            marked.append(0)
            for i in range(first[z], end[z]):
                blk[elems[i]] = z
            made.append((b, z))
        self.touched.clear()
        return made


def _c64(values: IntArray) -> IntArray:
    return np.ascontiguousarray(values, dtype=np.int64)


def paige_tarjan(lts: LTS, *, ignore_status: bool = False) -> IntArray:
    """Strong bisimilarity classes by the O(m log n) Paige–Tarjan–Fernandez algorithm.

    Parameters
    ----------
    lts : LTS
        The transition system; ``tau`` and ``tick`` are ordinary labels here.
    ignore_status : bool
        Do not tell ok states from abort states (running states stay apart).

    Returns
    -------
    numpy.ndarray
        Canonical block id per state (see :func:`robotschemas.equivalence.canonical`).

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS, OK, ABORT
    >>> lts = LTS.from_edges(3, [(0, "a", 1), (0, "a", 2)], status=[0, OK, ABORT])
    >>> paige_tarjan(lts).tolist(), paige_tarjan(lts, ignore_status=True).tolist()
    ([0, 1, 2], [0, 1, 1])
    """
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    return refine_from(lts, status_classes(lts, ignore_status))


def refine_from(lts: LTS, start: IntArray) -> IntArray:
    """The coarsest stable refinement of the partition ``start`` (Paige–Tarjan).

    ``start`` must refine the status classes and be coarser than (or equal to) strong
    bisimilarity, as every partition that a refinement algorithm reaches on its way
    is: the result is then the bisimilarity classes.
    """
    core = native()
    if core is not None:
        out = np.empty(lts.num_states, dtype=np.int64)
        core.paige_tarjan(len(lts.labels), _c64(lts.src), _c64(lts.lab), _c64(lts.dst),
                          canonical(start), out)
        return canonical(out)
    n, m = lts.num_states, lts.num_transitions
    blocks = _Blocks(canonical(start))
    src: list[int] = lts.src.tolist()
    lab: list[int] = lts.lab.tolist()
    # make the blocks stable with respect to the whole state set, label by label
    by_label = np.argsort(lts.lab, kind="stable")
    label_starts = np.searchsorted(lts.lab[by_label], np.arange(len(lts.labels) + 1))
    for a in range(len(lts.labels)):
        for t in by_label[label_starts[a] : label_starts[a + 1]].tolist():
            blocks.mark(src[t])
        blocks.split()
    # count cells: one per (source, label, compound block of target)
    key = lts.src * max(1, len(lts.labels)) + lts.lab
    order = np.argsort(key, kind="stable")
    ordered = key[order]
    cell_of = np.empty(key.shape[0], dtype=np.int64)
    cell_of[order] = np.cumsum(np.r_[True, ordered[1:] != ordered[:-1]]) - 1
    tcell: list[int] = cell_of.tolist()
    cnt: list[int] = np.bincount(cell_of).tolist() if key.size else []
    # incoming transitions per state
    in_order = np.argsort(lts.dst, kind="stable")
    in_off = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(lts.dst, minlength=n), out=in_off[1:])
    incoming: list[int] = in_order.tolist()
    in_first: list[int] = in_off.tolist()
    # compound blocks: member lists with positions for O(1) removal
    members: list[list[int]] = [list(range(len(blocks)))]
    comp_of: list[int] = [0] * len(blocks)
    pos_in: list[int] = list(range(len(blocks)))
    stack: list[int] = [0] if len(blocks) > 1 else []
    stamp: list[int] = [0] * n
    new_cell: list[int] = [0] * n
    old_cell: list[int] = [0] * n
    clock = 0
    elems = blocks.elems
    del m

    def register(made: list[tuple[int, int]]) -> None:
        for old, new in made:
            c = comp_of[old]
            comp_of.append(c)
            pos_in.append(len(members[c]))
            members[c].append(new)
            if len(members[c]) == 2:
                stack.append(c)

    while stack:
        c = stack[-1]
        group = members[c]
        if len(group) < 2:
            stack.pop()
            continue
        b = group[0] if blocks.size(group[0]) <= blocks.size(group[1]) else group[1]
        last = group[-1]
        group[pos_in[b]] = last
        pos_in[last] = pos_in[b]
        group.pop()
        comp_of[b] = len(members)
        pos_in[b] = 0
        members.append([b])
        # the transitions into B, grouped by label (snapshot before any split)
        per_label: dict[int, list[int]] = {}
        for i in range(blocks.first[b], blocks.end[b]):
            x = elems[i]
            for j in range(in_first[x], in_first[x + 1]):
                t = incoming[j]
                per_label.setdefault(lab[t], []).append(t)
        for trans in per_label.values():
            clock += 1
            sources: list[int] = []
            for t in trans:
                s = src[t]
                if stamp[s] != clock:
                    stamp[s] = clock
                    new_cell[s] = len(cnt)
                    cnt.append(0)
                    old_cell[s] = tcell[t]
                    sources.append(s)
                cnt[tcell[t]] -= 1
                nc = new_cell[s]
                cnt[nc] += 1
                tcell[t] = nc
            for s in sources:
                blocks.mark(s)
            register(blocks.split())
            for s in sources:
                if cnt[old_cell[s]] == 0:  # no a-move into S \ B
                    blocks.mark(s)
            register(blocks.split())
    return canonical(np.asarray(blocks.blk, dtype=np.int64))
