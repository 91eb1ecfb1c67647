"""Branching bisimulation by signature refinement (Blom & Orzan) over numpy arrays.

Branching bisimulation (van Glabbeek & Weijland 1996), divergence-blind, with ``tau``
the invisible label and the status a state predicate: related states have equal
status.  Two steps:

1. :func:`collapse_tau_cycles` merges every strongly connected component of the
   ``tau``-graph (restricted to ``tau``-moves between states of equal status); states
   on a ``tau``-cycle are branching bisimilar, and afterwards the ``tau``-graph is
   acyclic, so every state has a *topological level*.
2. Rounds of signature refinement: with ``B`` the current partition, a ``tau``-move
   inside a block is *inert* and ::

       sig(s) = {(a, B(t)) : s -tau->* s' -a-> t, the tau path inside B(s),
                 not (a = tau and B(t) = B(s))}
              = own(s)  ∪  ⋃ { sig(s') : s -tau-> s' inert }

   which is computed level by level (states whose inert successors are all done),
   hashed like in :mod:`.signature`, and every block split by hash.  The last round
   also compares the exact sorted signatures within each block, so a hash collision
   cannot leave an unstable block.

Cost per round: O(S log S) where ``S`` is the total signature size (at most ``n`` times
the number of distinct pairs, typically a small multiple of ``m``), plus O(depth) numpy
calls; at most ``n`` rounds.  Worst case therefore polynomial, not O(m log n); see
``docs/equivalence.md``.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(4, [(0, "tau", 1), (1, "a", 2), (3, "a", 2)])
>>> branching_signature(lts).tolist()
[0, 0, 1, 0]
"""

from __future__ import annotations

import numpy as np

from robotschemas.equivalence._accel import native
from robotschemas.equivalence._common import (
    IntArray,
    canonical,
    check_bool,
    check_lts,
    csr,
    gather_ranges,
    members,
    status_classes,
    tau_id,
    unique_triples,
)
from robotschemas.equivalence.signature import same_sets, set_hash, sorted_pairs
from robotschemas.semantics.lts import LTS

__all__ = [
    "BranchingSignatures",
    "branching_signature",
    "collapse_tau_cycles",
    "refine_rounds",
]


def tau_sccs(n: int, src: IntArray, dst: IntArray) -> IntArray:
    """Strongly connected components (iterative Tarjan); component id per node."""
    core = native()
    if core is not None:
        comp_out = np.empty(n, dtype=np.int64)
        core.sccs(np.ascontiguousarray(src, dtype=np.int64),
                  np.ascontiguousarray(dst, dtype=np.int64), comp_out)
        return comp_out
    order, off = csr(src, n)
    succ: list[int] = dst[order].tolist()
    first: list[int] = off.tolist()
    index = [-1] * n
    low = [0] * n
    comp = [-1] * n
    on_stack = [False] * n
    stack: list[int] = []
    counter = 0
    ncomp = 0
    for root in range(n):
        if index[root] >= 0:
            continue
        work = [(root, first[root])]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            v, i = work[-1]
            if i < first[v + 1]:
                work[-1] = (v, i + 1)
                w = succ[i]
                if index[w] < 0:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, first[w]))
                elif on_stack[w] and index[w] < low[v]:
                    low[v] = index[w]
                continue
            work.pop()
            if work:
                u = work[-1][0]
                if low[v] < low[u]:
                    low[u] = low[v]
            if low[v] == index[v]:
                while True:
                    w = stack.pop()
                    on_stack[w] = False
                    comp[w] = ncomp
                    if w == v:
                        break
                ncomp += 1
    return np.asarray(comp, dtype=np.int64)


def collapse_tau_cycles(lts: LTS, ignore_status: bool = False) -> tuple[LTS, IntArray]:
    """Merge the ``tau``-cycles of equal-status states; returns the LTS and state map.

    The result has one state per component, the transitions mapped and deduplicated
    and the ``tau``-self-loops dropped; it is branching bisimilar to ``lts`` state by
    state through the returned map.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "tau", 0), (1, "a", 2)])
    >>> small, where = collapse_tau_cycles(lts)
    >>> small.num_states, where.tolist(), list(small.transitions())
    (2, [0, 0, 1], [(0, 'a', 1)])
    """
    n = lts.num_states
    tau = tau_id(lts)
    cls = status_classes(lts, ignore_status)
    is_tau = (lts.lab == tau) & (cls[lts.src] == cls[lts.dst])
    comp = canonical(tau_sccs(n, lts.src[is_tau], lts.dst[is_tau]))
    k = int(comp.max()) + 1
    status = np.zeros(k, dtype=np.int8)
    status[comp] = lts.status
    s, a, t = comp[lts.src], lts.lab, comp[lts.dst]
    keep = ~((a == tau) & (s == t))
    trip = unique_triples(s[keep], a[keep], t[keep], k, len(lts.labels))
    small = LTS(
        labels=lts.labels,
        initial=int(comp[lts.initial]),
        status=status,
        src=trip[:, 0].astype(np.int64),
        lab=trip[:, 1].astype(np.int64),
        dst=trip[:, 2].astype(np.int64),
        complete=lts.complete,
    )
    return small, comp


def tau_levels(n: int, src: IntArray, dst: IntArray) -> IntArray:
    """Longest-path height of each node in an acyclic graph (sinks have height 0)."""
    outdeg = np.bincount(src, minlength=n)
    r_order, r_off = csr(dst, n)
    r_src = src[r_order]
    level = np.zeros(n, dtype=np.int64)
    frontier = np.flatnonzero(outdeg == 0)
    height = 0
    while frontier.size:
        level[frontier] = height
        pos, _ = gather_ranges(r_off[frontier], r_off[frontier + 1] - r_off[frontier])
        preds = r_src[pos]
        np.subtract.at(outdeg, preds, 1)
        frontier = members(preds[outdeg[preds] == 0], n)
        height += 1
    return level


def branching_signature(lts: LTS, *, ignore_status: bool = False, seed: int = 0) -> IntArray:
    """Branching bisimilarity classes by Blom–Orzan signature refinement.

    Parameters
    ----------
    lts : LTS
        The transition system; ``tau`` is the invisible label.
    ignore_status : bool
        Do not tell ok from abort states.
    seed : int
        Seed of the signature hash; the result does not depend on it.

    Returns
    -------
    numpy.ndarray
        Canonical block id per state.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(4, [(0, "tau", 1), (0, "b", 3), (1, "a", 2), (3, "a", 2)])
    >>> branching_signature(lts).tolist()
    [0, 1, 2, 1]
    """
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    small, where = collapse_tau_cycles(lts, ignore_status)
    return canonical(_refine(small, ignore_status, seed)[where])


class BranchingSignatures:
    """Exact branching signatures of a ``tau``-cycle-free LTS for any partition.

    ``signatures(blk, bound)`` returns, per state, the sorted run
    ``buf[start[s]:start[s] + length[s]]`` of keys ``label * bound + block``
    (block ids must be below ``bound``).
    """

    def __init__(self, lts: LTS, ignore_status: bool) -> None:
        n = self.n = lts.num_states
        self.tau = tau_id(lts)
        cls = status_classes(lts, ignore_status)
        is_tau = (lts.lab == self.tau) & (cls[lts.src] == cls[lts.dst])
        t_src, t_dst = lts.src[is_tau], lts.dst[is_tau]
        level = tau_levels(n, t_src, t_dst)
        self.by_level = np.argsort(level, kind="stable")
        self.level_off = np.searchsorted(level[self.by_level], np.arange(int(level.max()) + 2))
        order, self.off = csr(lts.src, n)
        self.s_lab, self.s_dst = lts.lab[order], lts.dst[order]
        t_order, self.t_off = csr(t_src, n)
        self.t_dst = t_dst[t_order]
        self.nlabels = max(1, len(lts.labels))

    def signatures(self, blk: IntArray, bound: int) -> tuple[IntArray, IntArray, IntArray]:
        n, tau = self.n, self.tau
        start = np.zeros(n, dtype=np.int64)
        length = np.zeros(n, dtype=np.int64)
        buf = np.zeros(max(16, 2 * self.s_lab.shape[0]), dtype=np.int64)
        used = 0
        key_bound = self.nlabels * bound
        off, t_off = self.off, self.t_off
        for lv in range(self.level_off.shape[0] - 1):
            states = self.by_level[self.level_off[lv] : self.level_off[lv + 1]]
            # own non-inert moves
            pos, seg = gather_ranges(off[states], off[states + 1] - off[states])
            lab, tgt = self.s_lab[pos], blk[self.s_dst[pos]]
            own = ~((lab == tau) & (tgt == blk[states[seg]]))
            seg_parts = [seg[own]]
            key_parts = [lab[own] * bound + tgt[own]]
            # signatures of inert tau-successors (all on lower levels)
            tpos, tseg = gather_ranges(t_off[states], t_off[states + 1] - t_off[states])
            succ = self.t_dst[tpos]
            inert = blk[succ] == blk[states[tseg]]
            succ, tseg = succ[inert], tseg[inert]
            if succ.size:
                spos, sseg = gather_ranges(start[succ], length[succ])
                seg_parts.append(tseg[sseg])
                key_parts.append(buf[spos])
            seg_all, key_all = sorted_pairs(
                np.concatenate(seg_parts), np.concatenate(key_parts), key_bound
            )
            k = seg_all.shape[0]
            if used + k > buf.shape[0]:
                buf = np.concatenate([buf, np.zeros(max(k, buf.shape[0]), dtype=np.int64)])
            buf[used : used + k] = key_all
            counts = np.bincount(seg_all, minlength=states.shape[0])
            start[states] = used + np.cumsum(counts) - counts
            length[states] = counts
            used += k
        return start, length, buf


def _refine(lts: LTS, ignore_status: bool, seed: int) -> IntArray:
    return refine_rounds(lts, ignore_status, seed)[0]


def refine_rounds(
    lts: LTS, ignore_status: bool, seed: int = 0, rounds: int | None = None
) -> tuple[IntArray, bool]:
    """Signature refinement of a ``tau``-cycle-free LTS from its status classes, for at
    most ``rounds`` rounds (None: to the end).

    Returns the partition reached (canonical) and whether it is stable (then it is
    branching bisimilarity); every partition on the way lies between the status
    classes and branching bisimilarity.
    """
    n = lts.num_states
    blk = status_classes(lts, ignore_status)
    sigs = BranchingSignatures(lts, ignore_status)
    count = int(blk.max()) + 1
    done = 0
    while rounds is None or done < rounds:
        done += 1
        start, length, buf = sigs.signatures(blk, n)
        pos, seg = gather_ranges(start, length)
        h = set_hash(seg, buf[pos], n, seed)
        perm = np.lexsort((h, blk))
        bs, hs = blk[perm], h[perm]
        new_group = np.r_[True, (bs[1:] != bs[:-1]) | (hs[1:] != hs[:-1])]
        new_blk = np.empty(n, dtype=np.int64)
        new_blk[perm] = np.cumsum(new_group) - 1
        new_count = int(new_blk.max()) + 1
        if new_count == count:
            if same_sets(blk, seg, buf[pos], n):
                return blk, True
            seed += 0x51ED2701  # pragma: no cover - needs a 64-bit hash collision
            continue  # pragma: no cover
        blk, count = new_blk, new_count
    return canonical(blk), False
