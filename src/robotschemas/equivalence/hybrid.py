"""Branching bisimilarity fast in practice and within O(m (log n + log |Act|)).

Signature refinement (:mod:`.branching`, numpy) settles most LTSs in a handful of
rounds (the benchmark's random and blown-up LTSs of 10^6 states: 4 rounds and one to
confirm), each round costing a few sorts of the transitions; but a ``tau``-ladder or a
chain needs a round per state, O(n m) in all.  Groote–Wijs (:mod:`.groote_wijs`) has the
O(m (log n + log |Act|)) bound but a larger constant.  :func:`branching_hybrid` runs
signature rounds up to a fixed budget and, if the partition is not stable by then,
hands the partition reached to Groote–Wijs, which refines it to the end (sound: every
partition signature refinement reaches lies between the status classes and branching
bisimilarity, and the coarsest stable refinement of any such partition is branching
bisimilarity).  The budget is a constant, so the whole run stays within
O(m (log n + log |Act|)): :data:`ROUNDS_NATIVE` rounds when the native Groote–Wijs
runs (it costs about as much as that many rounds at 10^6 states: a ski-rental choice,
at most about twice the better of the two), :data:`ROUNDS_PYTHON` with the pure-Python
one (about 50 times slower).

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> ladder = LTS.from_edges(5, [(0, "tau", 1), (1, "tau", 2), (2, "tau", 3), (3, "a", 4),
...                             (1, "b", 4)])
>>> branching_hybrid(ladder).tolist(), branching_hybrid(ladder, rounds=0).tolist()
([0, 0, 1, 1, 2], [0, 0, 1, 1, 2])
"""

from __future__ import annotations

from robotschemas.equivalence._accel import native
from robotschemas.equivalence._common import IntArray, canonical, check_bool, check_lts
from robotschemas.equivalence.branching import collapse_tau_cycles, refine_rounds
from robotschemas.equivalence.groote_wijs import refine_collapsed
from robotschemas.semantics.lts import LTS

from ..errors import RSTypeError, RSValueError

__all__ = ["ROUNDS_NATIVE", "ROUNDS_PYTHON", "branching_hybrid"]

#: signature rounds before the hand-over when the native Groote–Wijs runs
ROUNDS_NATIVE = 24
#: signature rounds before the hand-over to the pure-Python Groote–Wijs
ROUNDS_PYTHON = 200


def branching_hybrid(
    lts: LTS, *, ignore_status: bool = False, seed: int = 0, rounds: int | None = None
) -> IntArray:
    """Branching bisimilarity classes: signature rounds, then Groote–Wijs if needed.

    Parameters
    ----------
    lts : LTS
        The transition system; ``tau`` is the invisible label.
    ignore_status : bool
        Do not tell ok from abort states (running states stay apart).
    seed : int
        Seed of the signature hash; the result does not depend on it.
    rounds : int, optional
        The budget of signature rounds (0: Groote–Wijs from the status classes);
        default :data:`ROUNDS_NATIVE` or :data:`ROUNDS_PYTHON`.

    Returns
    -------
    numpy.ndarray
        Canonical block id per state.
    """
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    if rounds is None:
        rounds = ROUNDS_NATIVE if native() is not None else ROUNDS_PYTHON
    if isinstance(rounds, bool) or not isinstance(rounds, int):
        raise RSTypeError(f"rounds must be an int, not {type(rounds).__name__}")
    if rounds < 0:
        raise RSValueError(f"rounds must not be negative, not {rounds}")
    small, where = collapse_tau_cycles(lts, ignore_status)
    blk, stable = refine_rounds(small, ignore_status, seed, rounds)
    if not stable:
        blk = refine_collapsed(small, ignore_status, blk)[0]
    return canonical(blk[where])
