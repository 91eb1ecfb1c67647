"""Comparing two LTSs, with a replayed witness when they differ.

:func:`compare` decides the equivalence on the disjoint union of the two reachable
parts (each first minimised with the fast default method, which does not change the
answer), then, if the initial states fall apart, explains why:

* strong / branching: the union of the two minimised LTSs is refined once more with
  :func:`~.history.refine`, which records every split, and a distinguishing formula
  is derived from that history (:func:`~.witness.distinguishing_formula`);
* trace: a shortest trace of one side only (:func:`~.traces.trace_difference`).

The witness is then checked by :func:`~.witness.replay` on the two *original* LTSs;
an unconfirmed witness is never returned (a failed check raises ``RuntimeError``,
which would be a bug).

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> left = LTS.from_edges(4, [(0, "a", 1), (1, "b", 2), (1, "c", 3)])
>>> right = LTS.from_edges(5, [(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "c", 4)])
>>> compare(left, right, "trace").equal
True
>>> result = compare(left, right, "strong")
>>> result.equal, result.witness.formula, result.witness.holds_in
(False, '<a>(<c>true & <b>true)', 0)
"""

from __future__ import annotations

from dataclasses import dataclass

from robotschemas.equivalence._common import (
    check_bool,
    check_equivalence,
    check_lts,
    disjoint_union,
    reachable,
    restrict,
)
from robotschemas.equivalence.branching import collapse_tau_cycles
from robotschemas.equivalence.formula import render
from robotschemas.equivalence.history import refine
from robotschemas.equivalence.minimize import minimize, partition
from robotschemas.equivalence.traces import trace_difference
from robotschemas.equivalence.witness import (
    Witness,
    distinguishing_formula,
    explain,
    main_trace,
    replay,
    trace_text,
)
from robotschemas.semantics.lts import LTS

from ..errors import RSValueError

__all__ = ["Comparison", "compare"]


@dataclass(frozen=True)
class Comparison:
    """The outcome of :func:`compare`.

    ``witness`` is None exactly when ``equal`` is true; otherwise it has been replayed
    on both LTSs.
    """

    equal: bool
    equivalence: str
    witness: Witness | None
    ignore_status: bool = False

    def __bool__(self) -> bool:
        return self.equal


def compare(
    lts1: LTS, lts2: LTS, equivalence: str = "strong", ignore_status: bool = False
) -> Comparison:
    """Decide whether the initial states of two LTSs are equivalent.

    Parameters
    ----------
    lts1, lts2 : LTS
        The two systems (called *left* and *right* in explanations).
    equivalence : {"strong", "branching", "trace"}
        Which equivalence; status is always respected unless ``ignore_status``.
    ignore_status : bool
        Identify ok and abort.

    Returns
    -------
    Comparison
        ``equal``, and a replayed :class:`~.witness.Witness` when not equal.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS, OK, ABORT
    >>> ok, abort = LTS.from_edges(1, [], status=[OK]), LTS.from_edges(1, [], status=[ABORT])
    >>> compare(ok, abort).witness.formula, compare(ok, abort, ignore_status=True).equal
    ('ok', True)
    """
    check_lts(lts1, "lts1")
    check_lts(lts2, "lts2")
    equivalence = check_equivalence(equivalence)
    ignore_status = check_bool(ignore_status, "ignore_status")
    if equivalence == "trace":
        for name, one in (("lts1", lts1), ("lts2", lts2)):
            clash = {"ok", "abort", "ended"} & set(one.labels)
            if clash:
                raise RSValueError(f"{name} uses the reserved label(s) {sorted(clash)}")
        diff = trace_difference(lts1, lts2, ignore_status)
        if diff is None:
            return Comparison(True, equivalence, None, ignore_status)
        trace, holds = diff
        witness = Witness(
            trace,
            trace_text(trace),
            holds,
            _explain_trace(trace, holds),
            equivalence,
            ignore_status,
        )
        return _confirmed(witness, lts1, lts2, ignore_status)
    q1 = minimize(restrict(lts1, reachable(lts1)), equivalence, ignore_status)
    q2 = minimize(restrict(lts2, reachable(lts2)), equivalence, ignore_status)
    union, off = disjoint_union(q1, q2)
    blocks = partition(union, equivalence, ignore_status=ignore_status)
    x, y = union.initial, off + q2.initial
    if blocks[x] == blocks[y]:
        return Comparison(True, equivalence, None, ignore_status)
    branching = equivalence == "branching"
    if branching:
        union, where = collapse_tau_cycles(union, ignore_status)
        x, y = int(where[x]), int(where[y])
    hist = refine(union, branching=branching, ignore_status=ignore_status)
    if hist.leaf[x] == hist.leaf[y]:
        raise RuntimeError("internal error: the refinement methods disagree")
    formula, holds = distinguishing_formula(hist, x, y)
    witness = Witness(
        main_trace(formula, branching),
        render(formula),
        holds,
        explain(formula, holds),
        equivalence,
        ignore_status,
    )
    return _confirmed(witness, lts1, lts2, ignore_status)


def _confirmed(witness: Witness, lts1: LTS, lts2: LTS, ignore_status: bool) -> Comparison:
    if not replay(witness, lts1, lts2):
        raise RuntimeError(f"internal error: witness {witness.formula!r} did not replay")
    return Comparison(False, witness.equivalence, witness, ignore_status)


def _explain_trace(trace: tuple[str, ...], holds: int) -> str:
    sides = ("left", "right")
    yes, no = sides[holds], sides[1 - holds]
    if trace and trace[-1] in ("ok", "abort", "ended"):
        steps, last = trace[:-1], f"end {trace[-1]}"
    else:
        steps, last = trace[:-1], f"do {trace[-1]}" if trace else "start"
    before = f"after {' '.join(steps)}, " if steps else ""
    by = f"by {' '.join(steps)}" if steps else "by internal moves alone"
    return f"{before}the {yes} process can {last}; no state the {no} process reaches {by} can"
