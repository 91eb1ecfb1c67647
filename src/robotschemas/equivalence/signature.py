"""Strong bisimulation by signature refinement over numpy arrays.

Round ``i`` gives every state the signature ``sig(s) = {(a, B(t)) : s -a-> t}`` with
respect to the partition of round ``i - 1`` and splits every block by signature
(Blom & Orzan 2003).  Three implementation choices make it fast:

* a signature is summarised by a 64-bit set hash (the wrapping sum of a mixed hash of
  each distinct pair), so a round is a handful of vectorised sorts and gathers;
* only *dirty* states are recomputed: states with a successor whose block id changed.
  When a block splits, the part holding its clean states (or else its largest part)
  keeps the old id, so the signatures of the other states stay valid;
* hashing can only merge, never wrongly split; the final partition is therefore
  checked *exactly* (every state's sorted pair list equals its block representative's)
  and refinement resumes with a fresh seed in the astronomically unlikely case that
  a hash collision left a block unstable.  Results are exact.

Each round costs O(m' log m') for the ``m'`` transitions of dirty states; the number of
rounds is at most the number of states (worst case O(n m log m), typically a few dozen
rounds on random systems).

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(4, [(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "b", 3)])
>>> strong_signature(lts).tolist()
[0, 1, 1, 2]
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from robotschemas.equivalence._common import (
    IntArray,
    canonical,
    check_bool,
    check_lts,
    csr,
    gather_ranges,
    members,
    status_classes,
    unique,
)
from robotschemas.semantics.lts import LTS

__all__ = ["strong_signature"]

U64 = npt.NDArray[np.uint64]
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLD = np.uint64(0x9E3779B97F4A7C15)


def mix64(values: IntArray, seed: int) -> U64:
    """The splitmix64 finaliser of ``values + seed + golden`` (vectorised, wrapping)."""
    z = values.astype(np.uint64) + np.uint64(seed & 0xFFFFFFFFFFFFFFFF)
    z += _GOLD
    z ^= z >> np.uint64(30)
    z *= _M1
    z ^= z >> np.uint64(27)
    z *= _M2
    z ^= z >> np.uint64(31)
    return z


def sorted_pairs(seg: IntArray, key: IntArray, key_bound: int) -> tuple[IntArray, IntArray]:
    """Distinct ``(seg, key)`` pairs sorted by ``seg`` then ``key``."""
    if seg.size == 0:
        return seg, key
    top = int(seg.max()) + 1
    if top * key_bound < 2**62:
        comp = unique(seg * key_bound + key)
        return comp // key_bound, comp % key_bound
    order = np.lexsort((key, seg))
    seg, key = seg[order], key[order]
    keep = np.ones(seg.shape[0], dtype=np.bool_)
    keep[1:] = (seg[1:] != seg[:-1]) | (key[1:] != key[:-1])
    return seg[keep], key[keep]


def set_hash(seg: IntArray, key: IntArray, count: int, seed: int) -> U64:
    """Per segment ``0..count-1``: wrapping sum of mixed keys (0 for empty segments)."""
    out = np.zeros(count, dtype=np.uint64)
    if seg.size:
        hashed = mix64(key, seed)
        starts = np.flatnonzero(np.r_[True, seg[1:] != seg[:-1]])
        out[seg[starts]] = np.add.reduceat(hashed, starts)
    return out


def same_sets(blk: IntArray, seg: IntArray, key: IntArray, n: int) -> bool:
    """Whether every state's sorted key list equals that of its block's first state.

    ``(seg, key)`` must be the distinct pairs of all states, sorted.
    """
    length = np.bincount(seg, minlength=n).astype(np.int64)
    start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(length, out=start[1:])
    rep = np.full(int(blk.max()) + 1, n, dtype=np.int64)
    np.minimum.at(rep, blk, np.arange(n, dtype=np.int64))
    rep_of = rep[blk]
    if not np.array_equal(length, length[rep_of]):
        return False
    pos, owner = gather_ranges(start[:-1], length)
    rep_pos = pos - start[owner] + start[rep_of[owner]]
    return bool(np.array_equal(key[pos], key[rep_pos]))


def strong_signature(lts: LTS, *, ignore_status: bool = False, seed: int = 0) -> IntArray:
    """Strong bisimilarity classes by (incremental, hashed, checked) signature refinement.

    Parameters
    ----------
    lts : LTS
        The transition system (``tau`` is an ordinary label).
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
    >>> from robotschemas.semantics.lts import LTS, OK
    >>> lts = LTS.from_edges(4, [(0, "a", 2), (1, "a", 3)], status=[0, 0, OK, 0])
    >>> strong_signature(lts).tolist()
    [0, 1, 2, 3]
    """
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    n = lts.num_states
    blk = status_classes(lts, ignore_status)
    order, off = csr(lts.src, n)
    s_lab = lts.lab[order]
    s_dst = lts.dst[order]
    r_order, r_off = csr(lts.dst, n)
    r_src = lts.src[r_order]
    key_bound = max(1, len(lts.labels)) * n
    while True:
        blk = _refine(blk, off, s_lab, s_dst, r_off, r_src, n, seed)
        seg, key = sorted_pairs(
            np.repeat(np.arange(n, dtype=np.int64), np.diff(off)),
            s_lab * n + blk[s_dst],
            key_bound,
        )
        if same_sets(blk, seg, key, n):
            return canonical(blk)
        seed += 0x51ED2701  # pragma: no cover - needs a 64-bit hash collision


def _refine(
    blk: IntArray,
    off: IntArray,
    s_lab: IntArray,
    s_dst: IntArray,
    r_off: IntArray,
    r_src: IntArray,
    n: int,
    seed: int,
) -> IntArray:
    blk = blk.copy()
    nblocks = int(blk.max()) + 1
    size = np.bincount(blk, minlength=n).astype(np.int64)
    block_hash = np.zeros(n, dtype=np.uint64)
    has_hash = np.zeros(n, dtype=np.bool_)  # whether block_hash is known (clean members)
    key_bound = (int(s_lab.max()) + 1 if s_lab.size else 1) * n
    dirty = np.arange(n, dtype=np.int64)
    while dirty.size:
        pos, seg = gather_ranges(off[dirty], off[dirty + 1] - off[dirty])
        seg, key = sorted_pairs(seg, s_lab[pos] * n + blk[s_dst[pos]], key_bound)
        h = set_hash(seg, key, dirty.shape[0], seed)
        b = blk[dirty]
        # group the dirty states by (block, hash)
        perm = np.lexsort((h, b))
        bs, hs = b[perm], h[perm]
        new_group = np.r_[True, (bs[1:] != bs[:-1]) | (hs[1:] != hs[:-1])]
        gstart = np.flatnonzero(new_group)
        gid = np.cumsum(new_group) - 1
        g_b, g_h = bs[gstart], hs[gstart]
        g_size = np.diff(np.r_[gstart, bs.shape[0]])
        dirty_in = np.bincount(g_b, weights=g_size, minlength=nblocks).astype(np.int64)
        clean = size[:nblocks] - dirty_in
        # the group that keeps the block id: the one matching the clean members' hash,
        # or (no clean members) the largest group of the block
        has_clean = clean[g_b] > 0
        matches_clean = has_clean & has_hash[g_b] & (g_h == block_hash[g_b])
        by_size = np.lexsort((-g_size, g_b))
        first_of_block = np.r_[True, g_b[by_size][1:] != g_b[by_size][:-1]]
        largest = np.zeros(g_b.shape[0], dtype=np.bool_)
        largest[by_size[first_of_block]] = True
        keeper = np.where(has_clean, matches_clean, largest)
        movers = np.flatnonzero(~keeper)
        # blocks without clean members take the hash of their keeping group
        kept_full = keeper & ~has_clean
        block_hash[g_b[kept_full]] = g_h[kept_full]
        has_hash[g_b[kept_full]] = True
        if movers.size == 0:
            break
        new_ids = nblocks + np.arange(movers.shape[0], dtype=np.int64)
        nblocks += movers.shape[0]
        group_new = np.full(g_b.shape[0], -1, dtype=np.int64)
        group_new[movers] = new_ids
        block_hash[new_ids] = g_h[movers]
        has_hash[new_ids] = True
        size[new_ids] = g_size[movers]
        np.subtract.at(size, g_b[movers], g_size[movers])
        state_new = group_new[gid]
        moved_mask = state_new >= 0
        moved = dirty[perm][moved_mask]
        blk[moved] = state_new[moved_mask]
        pos, _ = gather_ranges(r_off[moved], r_off[moved + 1] - r_off[moved])
        dirty = members(r_src[pos], n)
    return blk
