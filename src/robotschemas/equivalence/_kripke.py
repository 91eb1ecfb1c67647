"""Branching bisimulation as stuttering equivalence: the LTS-to-Kripke reduction.

Input: an LTS whose ``tau``-graph between equal-status states is acyclic (the output of
:func:`.branching.collapse_tau_cycles`).  Output: one unlabelled edge relation on
``N = n + X`` nodes and an initial partition, such that divergence-blind stuttering
equivalence (the "whole path" version: every state of a mimicking ``tau``-path stays
related) restricted to nodes ``0..n-1`` is exactly branching bisimilarity with the
status as a state predicate:

* node ``s < n`` is state ``s``, initially in the block of its status class;
* every visible transition ``s -a-> t`` (``a != tau``) becomes ``s -> x(a, t) -> t``
  through a node ``x(a, t)`` shared by all ``a``-transitions into ``t``; the nodes
  ``x(a, ·)`` start in one block per action ``a``.  Sharing is sound because
  ``x(a, t)`` has the single edge to ``t`` and ``x(a, t) ~ x(a, t')`` iff ``t ~ t'``;
* a ``tau``-move stays a direct edge ``s -> t``.  Between states of different status
  it joins different initial blocks and so is never inert (no separate action label is
  needed: a direct edge into another block is matched exactly as the pair
  ``(tau, block)`` is in branching bisimulation); inside a status class it is an
  *inert candidate*, the only kind of edge that can ever lie inside a block.

``X`` is at most the number of visible transitions and the edge count at most twice
the transition count, so ``log N = O(log n + log |Act|)``.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> k = kripke(LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2), (0, "a", 2)]), False)
>>> k.n, k.src.tolist(), k.dst.tolist(), k.candidate.tolist(), k.initial.tolist()
(4, [0, 1, 0, 3], [1, 3, 3, 2], [True, False, False, False], [0, 0, 0, 1])
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from robotschemas.equivalence._common import (
    BoolArray,
    IntArray,
    canonical,
    status_classes,
    tau_id,
)
from robotschemas.semantics.lts import LTS

__all__ = ["Kripke", "kripke"]


class Kripke(NamedTuple):
    """Nodes ``0..n-1``; edges ``src[i] -> dst[i]``; ``candidate``: may be inert."""

    n: int
    src: IntArray
    dst: IntArray
    candidate: BoolArray
    initial: IntArray


def kripke(lts: LTS, ignore_status: bool, start: IntArray | None = None) -> Kripke:
    """The Kripke structure of ``lts`` (see the module docstring).

    ``start`` (canonical block ids per state, finer than the status classes and coarser
    than branching bisimilarity) replaces the status classes as the states' initial
    blocks: the refinement then starts from it, and only ``tau``-moves inside one of
    its blocks are inert candidates.
    """
    n = lts.num_states
    tau = tau_id(lts)
    cls = status_classes(lts, ignore_status) if start is None else start
    src, lab, dst = lts.src, lts.lab, lts.dst
    direct = lab == tau
    visible = ~direct
    key = lab[visible] * n + dst[visible]
    if key.size:
        distinct, inverse = np.unique(key, return_inverse=True)
    else:
        distinct = inverse = np.zeros(0, dtype=np.int64)
    x = distinct.shape[0]
    x_nodes = np.arange(n, n + x, dtype=np.int64)
    new_src = np.concatenate([src[direct], src[visible], x_nodes]).astype(np.int64)
    new_dst = np.concatenate([dst[direct], n + inverse.reshape(-1), distinct % n])
    candidate = np.zeros(new_src.shape[0], dtype=np.bool_)
    d = int(direct.sum())
    candidate[:d] = cls[src[direct]] == cls[dst[direct]]
    k = int(cls.max()) + 1 if n else 0
    initial = canonical(np.concatenate([cls, k + distinct // n]))
    return Kripke(n + x, new_src, new_dst.astype(np.int64), candidate, initial)
