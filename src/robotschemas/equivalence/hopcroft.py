"""Strong bisimulation in O(m log n) by batched Paige–Tarjan refinement over numpy arrays.

The algorithm is Paige–Tarjan with labels and count cells (see :mod:`.partition`),
rearranged so that each *round* processes many splitters at once with a fixed number
of vectorised numpy calls, in the manner of Hopcroft's "all but the largest" rule.

Invariants.  The blocks ``Q`` refine the status classes; the *constellations* are unions
of blocks and ``Q`` is stable with respect to every constellation ``C`` and label ``a``
(in a block, either every state or no state has an ``a``-move into ``C``).  At the start
of every round each compound constellation is the set of pieces of one block that split
in the previous round (the initial constellation: all states, split by status and by the
set of outgoing labels).  So constellations need not be stored: a round takes every such
family of pieces, keeps its largest piece as the old constellation and makes every other
piece ``B`` a constellation of its own; each such ``B`` has ``|B| <= |C| / 2``.

Count cells.  Every transition ``e = s -a-> t`` has ``cell[e]``, the group of the
transitions from ``s`` with label ``a`` into the constellation of ``t``; ``cnt[c]`` is the
size of group ``c``.  A round gathers the transitions into the chosen pieces (a CSR by
target, built once), sorts them by (old cell, piece), gives each group a new cell and
takes its size off the old one.  A state ``s`` touched with label ``a`` into piece ``B``
(of the family of ``C``) gets the key piece ``(a, B, cnt[old cell] > 0)``, the flag
telling whether ``s`` can still do ``a`` into the rest ``C \\ ...`` of the family (its
largest piece).  States with equal key sets stay together; states that are not touched
all have the same (empty) key, because the block was stable with respect to ``C``.
Splitters of different families are independent, and several pieces of one family are
correct together for the same reason: the key records every piece hit and whether the
rest is hit.  Key sets are summarised by a 64-bit hash (wrapping sum of splitmix64 of the
pieces); touched states are sorted by (block, hash) and moved, grouped, to the tail of
their block's slice (only the touched states and as many displaced ones are written).
The untouched states keep the block id, and so does one group of a block that has
no untouched state.

Layout.  ``order`` (states, every block a contiguous slice ``bstart[b]:bend[b]``),
``pos``, ``blk``; transitions sorted by target (``r_src``, ``r_lab``, offsets ``r_off``);
``cell`` per transition and ``cnt`` per cell (dead cells are compacted away when the
array fills up, so memory stays O(n + m)).

Exactness.  Hashing can merge different key sets but never splits equal ones, and every
split made is justified (the key pieces are exact), so the partition is always coarser
than or equal to bisimilarity.  At the end it is checked exactly (each state's sorted
list of ``(label, block of target)`` equals its block representative's; O(m log m));
after a collision refinement restarts from the current partition with a new seed.

Complexity.  A state is gathered only as a member of a chosen piece, whose size is at
most half of the constellation it leaves, so at most ``log2 n`` times; a transition is
gathered at most ``log2 n`` times (when its target is).  All other work of a round is
proportional to its gathered transitions and states (touched states, reordered slice
positions, new blocks, pieces), except that grouping uses numpy sorts: a round with
``g`` gathered transitions costs O(g log g), so the whole refinement is
**O(m log n · log m)** comparisons (the O(m log n) of Paige–Tarjan times the sort
factor), plus O(m) per compaction of the cell array (capacity 2m), which happens only
when the cells created since the last one plus the round's gathered transitions exceed
``m``, so it is charged to those; plus a fixed number of numpy calls per round (at most
``n`` rounds, as each round needs a block created by the previous one: 3 rounds on
random LTSs of 10^6 states, but ``n - 1`` on a chain ``a -> a -> ...``, about 0.15 ms
each).  Set-up and final check O(m log m).  Memory O(n + m).
:func:`strong_hopcroft_stats` reports rounds and gathered work, so the bound is tested.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(4, [(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "b", 3)])
>>> strong_hopcroft(lts).tolist()
[0, 1, 1, 2]
>>> blocks, stats = strong_hopcroft_stats(lts)
>>> stats.rounds, stats.gathered_transitions
(1, 2)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from robotschemas.equivalence._common import (
    IntArray,
    canonical,
    check_bool,
    check_lts,
    gather_ranges,
    status_classes,
)
from robotschemas.equivalence.partition import refine_from
from robotschemas.equivalence.signature import mix64, same_sets, set_hash, sorted_pairs
from robotschemas.semantics.lts import LTS

from ..errors import RSTypeError, RSValueError

__all__ = ["HAND_OVER_ROUNDS", "HopcroftStats", "strong_hopcroft", "strong_hopcroft_stats"]

U64 = npt.NDArray[np.uint64]

_RESEED = 0x51ED2701


@dataclass
class HopcroftStats:
    """Work done by :func:`strong_hopcroft_stats`.

    ``rounds``: refinement rounds (summed over restarts); ``gathered_transitions`` and
    ``gathered_states``: transitions into / states of chosen pieces, summed over rounds;
    ``restarts``: reruns after a hash collision left the partition unstable.
    """

    rounds: int = 0
    gathered_transitions: int = 0
    gathered_states: int = 0
    restarts: int = 0
    #: the round after which the rest was handed to Paige–Tarjan (0: not handed over)
    handed_over: int = 0


def strong_hopcroft(lts: LTS, *, ignore_status: bool = False, seed: int = 0) -> IntArray:
    """Strong bisimilarity classes by batched O(m log n) Paige–Tarjan refinement.

    Parameters
    ----------
    lts : LTS
        The transition system (``tau`` is an ordinary label).
    ignore_status : bool
        Do not tell ok from abort states (running states stay apart).
    seed : int
        Seed of the key-set hash; the result does not depend on it.

    Returns
    -------
    numpy.ndarray
        Canonical block id per state.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS, OK, ABORT
    >>> lts = LTS.from_edges(3, [(0, "a", 1), (0, "a", 2)], status=[0, OK, ABORT])
    >>> strong_hopcroft(lts).tolist(), strong_hopcroft(lts, ignore_status=True).tolist()
    ([0, 1, 2], [0, 1, 1])
    """
    return strong_hopcroft_stats(lts, ignore_status=ignore_status, seed=seed)[0]


#: hand over to Paige–Tarjan after at least this many rounds if the recent ones were
#: small ...
HAND_OVER_ROUNDS = 64
#: ... gathering fewer elements per round on average than this (a round's numpy calls
#: cost about as much as handling this many elements one by one in Python) ...
HAND_OVER_WORK = 2048
#: ... and once the rounds have cost what Paige–Tarjan would cost on the whole LTS
#: (a round of small numpy calls is about 100 times the per-element cost of the plain
#: Python Paige–Tarjan): so a chain refined a state at a time costs at most about twice
#: what the better of the two would have cost (the ski-rental rule)
ROUNDS_PER_ELEMENT = 1 / 100


def strong_hopcroft_stats(
    lts: LTS, *, ignore_status: bool = False, seed: int = 0, hash_bits: int = 64,
    hand_over: int = HAND_OVER_ROUNDS,
) -> tuple[IntArray, HopcroftStats]:
    """:func:`strong_hopcroft` that also returns its :class:`HopcroftStats`.

    ``hash_bits`` (1..64) truncates the key-set hash, for testing the collision path:
    the result is exact for every value, only the number of restarts changes.
    ``hand_over`` (default :data:`HAND_OVER_ROUNDS`): after at least that many rounds,
    and at least ``(n + m) / 100``, a run of ``hand_over`` small rounds (a long chain
    refined a state at a time) hands the partition reached to
    :func:`~.partition.refine_from` (Paige–Tarjan in plain Python, O(m log n)); 0
    never hands over.
    """
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    if isinstance(hash_bits, bool) or not isinstance(hash_bits, int | np.integer):
        raise RSTypeError(f"hash_bits must be an int, not {type(hash_bits).__name__}")
    if not 1 <= hash_bits <= 64:
        raise RSValueError(f"hash_bits must be in 1..64, not {hash_bits}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise RSTypeError(f"seed must be an int, not {type(seed).__name__}")
    mask = np.uint64((1 << int(hash_bits)) - 1)
    seed = int(seed)
    n = lts.num_states
    labels = max(1, len(lts.labels))
    r_order = _sort_by(lts.dst, n)
    r_off = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(lts.dst, minlength=n), out=r_off[1:])
    r_src = lts.src[r_order]
    r_lab = lts.lab[r_order]
    stats = HopcroftStats()
    blk = status_classes(lts, ignore_status)
    key_bound = labels * n
    state_of = lts.src
    while True:
        refinement = _Refinement(blk, labels, r_src, r_lab, r_off, seed, mask)
        blk = refinement.run(stats, hand_over)
        if refinement.unfinished:
            stats.handed_over = stats.rounds
            return refine_from(lts, blk), stats
        seg, key = sorted_pairs(state_of, lts.lab * n + blk[lts.dst], key_bound)
        if same_sets(blk, seg, key, n):
            return canonical(blk), stats
        stats.restarts += 1
        seed += _RESEED


def _ranges(starts: IntArray, lengths: IntArray, tag: IntArray) -> tuple[IntArray, IntArray]:
    """The positions of ``range(starts[i], starts[i] + lengths[i])`` for all ``i``, each
    with ``tag[i]``."""
    total = int(lengths.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    shift = np.repeat(starts - (np.cumsum(lengths) - lengths), lengths)
    shift += np.arange(total, dtype=np.int64)
    return shift, np.repeat(tag, lengths)


def _sort_by(key: IntArray, bound: int) -> IntArray:
    """A stable sorting permutation of ``key`` (values in ``0..bound-1``).

    Packs each key with its index and sorts the packed integers (much faster in numpy
    than an index sort) when that fits in 63 bits.
    """
    bits = max(1, int(key.shape[0]).bit_length())
    if (max(1, bound) << bits) >= 2**63:  # pragma: no cover - needs > 2^31 states
        return np.argsort(key, kind="stable").astype(np.int64)
    packed = np.sort((key << bits) | np.arange(key.shape[0], dtype=np.int64))
    return packed & ((1 << bits) - 1)


def _initial_cells(pair: IntArray, bound: int) -> tuple[IntArray, IntArray, IntArray]:
    """Distinct values of ``pair`` (sorted), each value's index, and their counts."""
    if bound <= 4 * pair.shape[0] + 1024:  # by counting
        present = np.zeros(bound, dtype=np.bool_)
        present[pair] = True
        distinct = np.flatnonzero(present)
        index = np.cumsum(present, dtype=np.int64) - 1
        cell = index[pair]
        return distinct, cell, np.bincount(cell, minlength=distinct.shape[0])
    distinct, cell, counts = np.unique(pair, return_inverse=True, return_counts=True)
    return distinct, cell.reshape(-1).astype(np.int64), counts.astype(np.int64)


class _Refinement:
    """The state of one refinement run: blocks, count cells and the pending families."""

    def __init__(
        self,
        init: IntArray,
        labels: int,
        r_src: IntArray,
        r_lab: IntArray,
        r_off: IntArray,
        seed: int,
        mask: np.uint64,
    ) -> None:
        n = init.shape[0]
        m = r_src.shape[0]
        self.n, self.labels, self.seed, self.mask = n, labels, seed, mask
        self.r_src, self.r_lab, self.r_off = r_src, r_lab, r_off
        # stable w.r.t. the constellation of all states: split by the outgoing label set
        upair, self.cell, first_cnt = _initial_cells(r_src * labels + r_lab, n * labels)
        label_hash = set_hash(upair // labels, upair % labels, n, seed) & mask
        self.order = np.lexsort((label_hash, init)).astype(np.int64)
        ib, ih = init[self.order], label_hash[self.order]
        fresh = np.r_[True, (ib[1:] != ib[:-1]) | (ih[1:] != ih[:-1])]
        self.blk = np.empty(n, dtype=np.int64)
        self.blk[self.order] = np.cumsum(fresh) - 1
        self.nb = int(self.blk[self.order[-1]]) + 1
        self.pos = np.empty(n, dtype=np.int64)
        self.pos[self.order] = np.arange(n, dtype=np.int64)
        self.bstart = np.zeros(n, dtype=np.int64)
        self.bend = np.zeros(n, dtype=np.int64)
        self.bstart[: self.nb] = np.flatnonzero(fresh)
        self.bend[: self.nb] = np.r_[self.bstart[1 : self.nb], n]
        self.cap = max(2 * m, 16)
        self.cnt = np.zeros(self.cap, dtype=np.int64)
        self.cnt[: upair.shape[0]] = first_cnt
        self.next_cell = upair.shape[0]
        self.hacc = np.zeros(n, dtype=np.uint64)  # per-state hash sums (zero between uses)
        self.scratch = np.zeros(n, dtype=np.int64)
        self.mark = np.zeros(n, dtype=np.bool_)
        # the families of pieces to process: piece block ids and their family index
        self.pieces = np.arange(self.nb, dtype=np.int64)
        self.family = np.zeros(self.nb, dtype=np.int64)
        self.families = 1

    def run(self, stats: HopcroftStats, hand_over: int = 0) -> IntArray:
        """Refine until a round splits nothing; returns the block of every state.

        With ``hand_over`` > 0, stop early (``unfinished``) once that many rounds have
        run and the last ones gathered little work each.
        """
        self.unfinished = False
        recent: list[int] = []
        at_least = max(hand_over, int((self.n + self.r_src.shape[0]) * ROUNDS_PER_ELEMENT))
        while self.pieces.shape[0] > 1:
            stats.rounds += 1
            before = stats.gathered_transitions + stats.gathered_states
            edges, ej = self._gather(stats)
            recent.append(stats.gathered_transitions + stats.gathered_states - before)
            if hand_over and stats.rounds >= at_least and len(recent) >= hand_over:
                if sum(recent[-hand_over:]) < hand_over * HAND_OVER_WORK:
                    self.unfinished = True
                    return self.blk
                del recent[:-hand_over]
            if edges.size == 0:
                break
            g_s, piece_hash = self._recount(edges, ej)
            del edges, ej
            if not self._split(g_s, piece_hash):
                break
        return self.blk

    def _gather(self, stats: HopcroftStats) -> tuple[IntArray, IntArray]:
        """Choose the splitters; their incoming transitions and splitter indices."""
        # every piece but one largest per family becomes a constellation (|B| <= |C|/2)
        pieces, family, bstart, bend = self.pieces, self.family, self.bstart, self.bend
        size = bend[pieces] - bstart[pieces]
        fmax = np.zeros(self.families, dtype=np.int64)
        np.maximum.at(fmax, family, size)
        cand = np.flatnonzero(size == fmax[family])
        self.scratch[family[cand]] = cand
        rest = np.ones(pieces.shape[0], dtype=np.bool_)
        rest[self.scratch[: self.families]] = False
        chosen = pieces[rest]
        spos, sj = _ranges(
            bstart[chosen], bend[chosen] - bstart[chosen], np.arange(chosen.shape[0])
        )
        states = self.order[spos]
        lo = self.r_off[states]
        edges, ej = _ranges(lo, self.r_off[states + 1] - lo, sj)
        stats.gathered_states += states.shape[0]
        stats.gathered_transitions += edges.shape[0]
        self.k = chosen.shape[0]
        return edges, ej

    def _recount(self, edges: IntArray, ej: IntArray) -> tuple[IntArray, U64]:
        """Move the gathered transitions to new cells; the hashed key piece per group."""
        g = edges.shape[0]
        if self.next_cell + g > self.cap:  # compact: renumber the live cells (at most m)
            live = np.zeros(self.cap, dtype=np.bool_)
            live[self.cell] = True
            self.cell = (np.cumsum(live, dtype=np.int64) - 1)[self.cell]
            kept = self.cnt[live]
            self.cap = max(self.cap, 2 * (kept.shape[0] + g))
            self.cnt = np.zeros(self.cap, dtype=np.int64)
            self.cnt[: kept.shape[0]] = kept
            self.next_cell = kept.shape[0]
        cell, cnt = self.cell, self.cnt
        # group by (old cell, splitter): the edges come sorted by splitter already
        perm = _sort_by(cell[edges], self.cap)
        e_sorted = edges[perm]
        j_sorted = ej[perm]
        del perm
        c_sorted = cell[e_sorted]
        fresh = np.r_[True, (c_sorted[1:] != c_sorted[:-1]) | (j_sorted[1:] != j_sorted[:-1])]
        gstart = np.flatnonzero(fresh)
        del fresh
        ng = gstart.shape[0]
        gsize = np.diff(gstart, append=g)
        g_old = c_sorted[gstart]
        g_j = j_sorted[gstart]
        e_first = e_sorted[gstart]
        del c_sorted, j_sorted, gstart
        # take the groups off their old cells; the first group reuses an emptied cell
        ofresh = np.r_[True, g_old[1:] != g_old[:-1]]
        ostart = np.flatnonzero(ofresh)
        uold = g_old[ostart]
        left = cnt[uold] - np.add.reduceat(gsize, ostart)
        cnt[uold] = left
        flag = (left > 0)[np.cumsum(ofresh) - 1]
        emptied = left == 0
        g_cell = np.empty(ng, dtype=np.int64)
        isnew = np.ones(ng, dtype=np.bool_)
        isnew[ostart[emptied]] = False
        g_cell[ostart[emptied]] = uold[emptied]
        nnew = ng - int(np.count_nonzero(emptied))
        g_cell[isnew] = np.arange(self.next_cell, self.next_cell + nnew, dtype=np.int64)
        self.next_cell += nnew
        cnt[g_cell] = gsize
        cell[e_sorted] = np.repeat(g_cell, gsize)
        del e_sorted, g_cell, isnew, gsize, ofresh, ostart, uold, left, emptied, g_old
        # the key piece (label, splitter, still has that label into the rest of C)
        piece = (g_j * self.labels + self.r_lab[e_first]) * 2 + flag
        return self.r_src[e_first], mix64(piece, self.seed)

    def _split(self, g_s: IntArray, piece_hash: U64) -> bool:
        """Split every block by the key sets of its touched states; False if none split."""
        order, pos, blk, bstart, bend = self.order, self.pos, self.blk, self.bstart, self.bend
        hacc, scratch, mark = self.hacc, self.scratch, self.mark
        np.add.at(hacc, g_s, piece_hash)
        del piece_hash
        idx = np.arange(g_s.shape[0], dtype=np.int64)
        scratch[g_s] = idx
        touched = g_s[scratch[g_s] == idx]
        del g_s, idx
        th = hacc[touched] & self.mask
        hacc[touched] = 0
        tb = blk[touched]
        # group the touched states by (block, hash sum); decide which blocks split
        perm = np.argsort(th)
        perm = perm[_sort_by(tb[perm], self.n)]
        ts, bs, hs = touched[perm], tb[perm], th[perm]
        del perm, touched, th, tb
        bnew = np.r_[True, bs[1:] != bs[:-1]]
        gnew = bnew | np.r_[False, hs[1:] != hs[:-1]]
        del hs
        brun = np.flatnonzero(bnew)
        run_of = np.cumsum(bnew) - 1
        rb = bs[brun]
        t_cnt = np.diff(brun, append=bs.shape[0])
        u_cnt = bend[rb] - bstart[rb] - t_cnt
        split = np.add.reduceat(gnew.astype(np.int64), brun) + (u_cnt > 0) >= 2
        if not split.any():
            return False
        keep = split[run_of]
        ts, gnew, run_of = ts[keep], gnew[keep], run_of[keep]
        sb, s_t, s_u = rb[split], t_cnt[split], u_cnt[split]
        own = (np.cumsum(split) - 1)[run_of]  # index among split blocks of each state
        tail = bstart[sb] + s_u
        # move the touched states to the tail of their slice, grouped
        ppos, _ = gather_ranges(tail, s_t)
        mark[ts] = True
        occupant = order[ppos]
        displaced = occupant[~mark[occupant]]
        mark[ts] = False
        free = pos[ts]
        free = free[free < tail[own]]
        order[free] = displaced
        pos[displaced] = free
        order[ppos] = ts
        pos[ts] = ppos
        # new block ids: every group except the first of a block without untouched states
        gfirst = np.flatnonzero(gnew)
        g_own = own[gfirst]
        g_lo = ppos[gfirst]
        g_len = np.diff(gfirst, append=ts.shape[0])
        keeper = np.r_[True, g_own[1:] != g_own[:-1]] & (s_u[g_own] == 0)
        movers = np.flatnonzero(~keeper)
        new_ids = np.arange(self.nb, self.nb + movers.shape[0], dtype=np.int64)
        self.nb += movers.shape[0]
        g_id = sb[g_own]
        g_id[movers] = new_ids
        bstart[new_ids] = g_lo[movers]
        bend[new_ids] = g_lo[movers] + g_len[movers]
        blk[ts] = np.repeat(g_id, g_len)
        kept_end = np.where(s_u > 0, tail, 0)
        kept_end[g_own[keeper]] = g_lo[keeper] + g_len[keeper]
        bend[sb] = kept_end
        # the next round's families: the pieces of each split block
        self.pieces = np.r_[sb, new_ids]
        self.family = np.r_[np.arange(sb.shape[0], dtype=np.int64), g_own[movers]]
        self.families = sb.shape[0]
        return True
