"""Split-by-splitter refinement (Groote–Vaandrager; Kanellakis–Smolka for strong).

Each *pass* looks at the partition ``P_T`` and splits every unstable block ``B`` by one
splitter ``(a, B')``: ``pos`` are the states of ``B`` that reach, by ``tau``-moves
inside ``B`` (*inert* moves), a state with a non-inert ``a``-move into ``B'``; ``neg``
the others.  In *strong* mode no move is inert (this is Kanellakis–Smolka).  In
*branching* mode (Groote & Vaandrager 1990) the ``tau``-cycles must have been collapsed
first; then ``B`` is unstable for ``(a, B')`` exactly when some state of ``B`` has a
direct ``a``-move into ``B'`` and some *bottom* state (no inert move) of ``B`` has not,
which is found for all splitters at once with a few sorts.

Cost: a pass is O(m log m) numpy work; there are at most ``n`` passes, so O(n m log m)
in the worst case (the classical Groote–Vaandrager bound is O(n m)).  Because a block
splits in two per pass, deep refinements need many passes (about 1000 for a random
LTS of 10^4 states): this is the slow reference among the partition algorithms; the
signature methods are the fast ones.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(4, [(0, "tau", 1), (1, "a", 2), (3, "a", 2)])
>>> groote_vaandrager(lts).tolist()
[0, 0, 1, 0]
"""

from __future__ import annotations

import numpy as np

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
)
from robotschemas.equivalence.branching import collapse_tau_cycles
from robotschemas.equivalence.signature import sorted_pairs
from robotschemas.semantics.lts import LTS

__all__ = ["groote_vaandrager", "kanellakis_smolka", "refine_by_splitters"]


def refine_by_splitters(lts: LTS, *, branching: bool, ignore_status: bool = False) -> IntArray:
    """Refine the status partition until stable, one splitter per block and pass.

    Returns the final block id per state (not canonical).  In branching mode ``lts``
    must have no ``tau``-cycles between equal-status states (see
    :func:`robotschemas.equivalence.branching.collapse_tau_cycles`).
    """
    n = lts.num_states
    tau = tau_id(lts) if branching else -1
    blk = status_classes(lts, ignore_status)
    k = int(blk.max()) + 1
    next_id = k
    src, lab, dst = lts.src, lts.lab, lts.dst
    bound = 3 * n + k + 1  # block ids stay below n before a pass, 3n after
    key_bound = max(1, len(lts.labels)) * bound
    while True:
        bs, bt = blk[src], blk[dst]
        inert = (lab == tau) & (bs == bt)
        bottom = np.ones(n, dtype=np.bool_)
        bottom[src[inert]] = False
        n_bottom = np.bincount(blk[bottom], minlength=bound)
        live = ~inert
        # distinct (source, label, target block) of the non-inert moves
        s_row, key = sorted_pairs(src[live], lab[live] * bound + bt[live], key_bound)
        if s_row.size == 0:
            break
        b_row = blk[s_row]
        perm = np.lexsort((key, b_row))
        gb, gk, gs = b_row[perm], key[perm], s_row[perm]
        new_group = np.r_[True, (gb[1:] != gb[:-1]) | (gk[1:] != gk[:-1])]
        gstart = np.flatnonzero(new_group)
        have = np.add.reduceat(bottom[gs].astype(np.int64), gstart)
        unstable = have < n_bottom[gb[gstart]]
        if not unstable.any():
            break
        cand = gstart[unstable]
        first = np.r_[True, gb[cand][1:] != gb[cand][:-1]]
        chosen = cand[first]
        ch_block = gb[chosen]
        in_pos = np.zeros(n, dtype=np.bool_)
        gid = np.cumsum(new_group) - 1
        is_chosen = np.zeros(gstart.shape[0], dtype=np.bool_)
        is_chosen[gid[chosen]] = True
        in_pos[gs[is_chosen[gid]]] = True
        if branching:
            _close_backwards(in_pos, src[inert], dst[inert], n)
        pos_id = np.full(bound, -1, dtype=np.int64)
        neg_id = np.full(bound, -1, dtype=np.int64)
        count = ch_block.shape[0]
        pos_id[ch_block] = next_id + 2 * np.arange(count)
        neg_id[ch_block] = next_id + 2 * np.arange(count) + 1
        touched = pos_id[blk] >= 0
        blk = canonical(np.where(touched, np.where(in_pos, pos_id[blk], neg_id[blk]), blk))
        next_id = int(blk.max()) + 1
    return blk


def _close_backwards(mark: np.ndarray, src: IntArray, dst: IntArray, n: int) -> None:
    """Extend ``mark`` to every state with a path of the given edges into it."""
    r_order, r_off = csr(dst, n)
    r_src = src[r_order]
    frontier = np.flatnonzero(mark)
    while frontier.size:
        pos, _ = gather_ranges(r_off[frontier], r_off[frontier + 1] - r_off[frontier])
        pre = members(r_src[pos], n)
        frontier = pre[~mark[pre]]
        mark[frontier] = True


def groote_vaandrager(lts: LTS, *, ignore_status: bool = False) -> IntArray:
    """Branching bisimilarity classes by Groote–Vaandrager-style refinement.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "tau", 0), (0, "a", 2), (2, "b", 2)])
    >>> groote_vaandrager(lts).tolist()
    [0, 0, 1]
    """
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    small, where = collapse_tau_cycles(lts, ignore_status)
    blk = refine_by_splitters(small, branching=True, ignore_status=ignore_status)
    return canonical(blk[where])


def kanellakis_smolka(lts: LTS, *, ignore_status: bool = False) -> IntArray:
    """Strong bisimilarity classes by the same refinement with no inert moves.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
    >>> kanellakis_smolka(lts).tolist()
    [0, 1, 2]
    """
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    return canonical(refine_by_splitters(lts, branching=False, ignore_status=ignore_status))
