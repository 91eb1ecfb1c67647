"""Signature refinement that records its history as a tree of blocks.

Used to explain inequivalence (:mod:`.witness`).  Round ``T`` computes, for partition
``P_T``, the signature of every state -- strong: ``{(a, B(t)) : s -a-> t}``;
branching: the same along inert ``tau``-paths (see :mod:`.branching`) -- and splits
every block into the groups of equal signature.  Each block is a tree node: the initial
(status) blocks are roots created at time 0, and the parts of a block split in round
``T`` are its children, created at time ``T + 1``.  So the block of state ``s`` in
``P_T`` is the last ancestor of its final block created at or before ``T``.

Signatures are hashed as in :mod:`.signature`; a final exact comparison guarantees the
result is the true bisimilarity (hashing can merge, never wrongly split).  Cost per
round as in :mod:`.signature` / :mod:`.branching` (full recomputation, no dirty-state
shortcut); the tree has fewer than ``2n`` nodes.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(4, [(0, "a", 1), (1, "b", 2), (3, "a", 2)])
>>> hist = refine(lts, branching=False)
>>> [hist.block_at(s, 0) for s in range(4)]
[0, 0, 0, 0]
>>> b = [hist.block_at(s, 1) for s in range(4)]
>>> b[0] == b[3], len(set(b)), hist.split_time[0], sorted(hist.children[0]) == sorted(set(b))
(True, 3, 0, True)
>>> c = hist.leaf.tolist()
>>> c[0] != c[3], hist.parent[c[0]] == b[0], hist.created[c[0]]
(True, True, 2)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robotschemas.equivalence._common import IntArray, csr, gather_ranges, status_classes
from robotschemas.equivalence.branching import BranchingSignatures
from robotschemas.equivalence.signature import same_sets, set_hash, sorted_pairs
from robotschemas.semantics.lts import LTS

__all__ = ["SplitHistory", "refine"]


@dataclass
class SplitHistory:
    """The tree of blocks made by :func:`refine` (see the module docstring)."""

    lts: LTS
    branching: bool
    ignore_status: bool
    bound: int
    parent: list[int] = field(default_factory=list)
    created: list[int] = field(default_factory=list)
    children: dict[int, list[int]] = field(default_factory=dict)
    split_time: dict[int, int] = field(default_factory=dict)
    leaf: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def block_at(self, state: int, time: int) -> int:
        """The block of ``state`` in partition ``P_time``."""
        b = int(self.leaf[state])
        while self.created[b] > time:
            b = self.parent[b]
        return b

    def ancestors(self, block: int) -> list[int]:
        """``block``, its parent, ..., up to its root."""
        chain = [block]
        while self.parent[chain[-1]] >= 0:
            chain.append(self.parent[chain[-1]])
        return chain


def refine(
    lts: LTS, *, branching: bool, ignore_status: bool = False, seed: int = 0
) -> SplitHistory:
    """Refine the status partition to bisimilarity, recording every split.

    In branching mode ``lts`` must have no ``tau``-cycles between equal-status states
    (see :func:`robotschemas.equivalence.branching.collapse_tau_cycles`).
    """
    n = lts.num_states
    blk = status_classes(lts, ignore_status)
    k = int(blk.max()) + 1
    bound = 2 * n + k + 1
    hist = SplitHistory(lts, branching, ignore_status, bound, [-1] * k, [0] * k)
    prepared = BranchingSignatures(lts, ignore_status) if branching else None
    order, off = csr(lts.src, n)
    s_lab, s_dst = lts.lab[order], lts.dst[order]
    state_of_pair = np.repeat(np.arange(n, dtype=np.int64), np.diff(off))
    key_bound = max(1, len(lts.labels)) * bound
    time = 0
    while True:
        if prepared is not None:
            start, length, buf = prepared.signatures(blk, bound)
            pos, seg = gather_ranges(start, length)
            key = buf[pos]
        else:
            seg, key = sorted_pairs(state_of_pair, s_lab * bound + blk[s_dst], key_bound)
        h = set_hash(seg, key, n, seed)
        perm = np.lexsort((h, blk))
        bs, hs = blk[perm], h[perm]
        new_group = np.r_[True, (bs[1:] != bs[:-1]) | (hs[1:] != hs[:-1])]
        gstart = np.flatnonzero(new_group)
        g_block = bs[gstart]
        splits = (
            np.r_[g_block[1:] == g_block[:-1], False] | np.r_[False, g_block[1:] == g_block[:-1]]
        )
        if not splits.any():
            if same_sets(blk, seg, key, n):
                break
            seed += 0x51ED2701  # pragma: no cover - needs a 64-bit hash collision
            continue  # pragma: no cover
        groups = np.flatnonzero(splits)
        first_new = len(hist.parent)
        g_new = np.full(gstart.shape[0], -1, dtype=np.int64)
        g_new[groups] = first_new + np.arange(groups.shape[0], dtype=np.int64)
        for g, node in zip(groups.tolist(), g_new[groups].tolist(), strict=True):
            b = int(g_block[g])
            hist.parent.append(b)
            hist.created.append(time + 1)
            hist.children.setdefault(b, []).append(node)
            hist.split_time[b] = time
        state_new = g_new[np.cumsum(new_group) - 1]
        moved = state_new >= 0
        blk = blk.copy()
        blk[perm[moved]] = state_new[moved]
        time += 1
    hist.leaf = blk
    return hist
