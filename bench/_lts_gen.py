"""Seeded LTS generators for the minimisation benchmark (bench/bench_minimize.py).

* :func:`random_lts`: every state gets 3 transitions with labels drawn from
  ``a, b, c, tau`` and uniformly random targets; the result is restricted to the states
  reachable from state 0 (so a little smaller than asked; report the real size).
* :func:`blown_up_lts`: a :func:`random_lts` of ``n // copies`` states in which every
  state is copied ``copies`` times and every transition of a copy goes to a random copy
  of its target.  Every copy is strongly bisimilar to its original, so the number of
  blocks of the big one equals that of the small one (also returned).
"""

from __future__ import annotations

import numpy as np

from robotschemas.equivalence._common import reachable, restrict
from robotschemas.semantics.lts import LTS

LABELS = ("a", "b", "c", "tau")


def random_lts(n: int, seed: int, out_degree: int = 3) -> LTS:
    """A random LTS on ``n`` states, restricted to the part reachable from state 0."""
    rng = np.random.default_rng(seed)
    src = np.repeat(np.arange(n, dtype=np.int64), out_degree)
    lab = rng.integers(0, len(LABELS), size=src.shape[0], dtype=np.int64)
    dst = rng.integers(0, n, size=src.shape[0], dtype=np.int64)
    full = LTS(LABELS, 0, np.zeros(n, dtype=np.int8), src, lab, dst)
    return restrict(full, reachable(full))


def blown_up_lts(n: int, seed: int, copies: int = 10) -> tuple[LTS, LTS]:
    """A blown-up LTS of about ``n`` states and the small LTS it was made from."""
    small = random_lts(max(1, n // copies), seed)
    rng = np.random.default_rng(seed + 1)
    k = small.num_transitions
    copy = np.tile(np.arange(copies, dtype=np.int64), k)
    src = np.repeat(small.src, copies) * copies + copy
    lab = np.repeat(small.lab, copies)
    dst = np.repeat(small.dst, copies) * copies + rng.integers(0, copies, size=k * copies)
    status = np.repeat(small.status, copies)
    big = LTS(small.labels, small.initial * copies, status, src, lab, dst.astype(np.int64))
    return big, small
