"""Choosing an algorithm, and building the quotient LTS.

:func:`partition` computes the equivalence classes of one LTS with the method asked
for (or the fastest suitable one); :func:`quotient` builds the LTS with one state per
block; :func:`minimize` is the two together.

=============  ==========================================================  =========
equivalence    methods (first: default for big inputs)                     module
=============  ==========================================================  =========
strong         ``hopcroft``, ``signature``, ``paige-tarjan``,              hopcroft,
               ``kanellakis-smolka``, ``naive``                            signature,
                                                                           partition
branching      ``signature``, ``groote-wijs``, ``groote-vaandrager``,      branching,
               ``naive``                                                   groote_wijs,
                                                                           splitting
trace          ``subset``                                                  traces
=============  ==========================================================  =========

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(3, [(0, "a", 1), (0, "a", 2)])
>>> small = minimize(lts)
>>> small.num_states, list(small.transitions())
(2, [(0, 'a', 1)])
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from robotschemas.equivalence._common import (
    IntArray,
    canonical,
    check_bool,
    check_equivalence,
    check_lts,
    tau_id,
    unique_triples,
)
from robotschemas.equivalence.branching import branching_signature
from robotschemas.equivalence.groote_wijs import groote_wijs
from robotschemas.equivalence.hopcroft import strong_hopcroft
from robotschemas.equivalence.naive import naive_branching, naive_strong
from robotschemas.equivalence.partition import paige_tarjan
from robotschemas.equivalence.signature import strong_signature
from robotschemas.equivalence.splitting import groote_vaandrager, kanellakis_smolka
from robotschemas.equivalence.traces import determinize, trace_partition
from robotschemas.semantics.lts import ABORT, LTS, OK

from ..errors import RSValueError

__all__ = ["METHODS", "check_method", "minimize", "minimize_with_blocks", "partition", "quotient"]

Method = Callable[..., IntArray]

METHODS: dict[str, dict[str, Method]] = {
    "strong": {
        "hopcroft": strong_hopcroft,
        "signature": strong_signature,
        "paige-tarjan": paige_tarjan,
        "kanellakis-smolka": kanellakis_smolka,
        "naive": naive_strong,
    },
    "branching": {
        "signature": branching_signature,
        "groote-wijs": groote_wijs,
        "groote-vaandrager": groote_vaandrager,
        "naive": naive_branching,
    },
    "trace": {"subset": trace_partition},
}

#: below this many states + transitions the pure-Python O(m log n) algorithm wins
SMALL = 200


def check_method(equivalence: str, method: Any) -> None:
    """Raise RSValueError (a ValueError) unless ``method`` is None or a method of ``equivalence``.

    >>> check_method("strong", "hopcroft")
    >>> check_method("trace", "hopcroft")
    Traceback (most recent call last):
    ...
    robotschemas.errors.RSValueError: method for trace must be one of subset, not 'hopcroft'
    """
    table = METHODS[equivalence]
    if method is not None and method not in table:
        raise RSValueError(
            f"method for {equivalence} must be one of {', '.join(table)}, not {method!r}"
        )


def _pick(lts: LTS, equivalence: str, method: Any) -> Method:
    check_method(equivalence, method)
    table = METHODS[equivalence]
    if method is None:
        if equivalence == "strong" and lts.num_states + lts.num_transitions < SMALL:
            return table["paige-tarjan"]
        return next(iter(table.values()))
    return table[method]


def partition(
    lts: LTS,
    equivalence: str = "strong",
    *,
    ignore_status: bool = False,
    method: str | None = None,
) -> IntArray:
    """The equivalence classes of the states of ``lts`` (canonical block ids).

    Parameters
    ----------
    lts : LTS
        The transition system.
    equivalence : {"strong", "branching", "trace"}
        Which equivalence; status is always respected unless ``ignore_status``.
    ignore_status : bool
        Identify ok and abort (running states stay apart from ended ones).
    method : str or None
        An algorithm from :data:`METHODS`; None picks the fastest suitable one.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
    >>> partition(lts).tolist(), partition(lts, "branching").tolist()
    ([0, 1, 2], [0, 0, 1])
    """
    check_lts(lts)
    equivalence = check_equivalence(equivalence)
    ignore_status = check_bool(ignore_status, "ignore_status")
    return _pick(lts, equivalence, method)(lts, ignore_status=ignore_status)


def quotient(lts: LTS, blocks: npt.ArrayLike, *, drop_inert_tau: bool = False) -> LTS:
    """The LTS with one state per block of ``blocks``.

    Transitions are mapped to blocks and deduplicated; the initial state is the block
    of the initial state; a block's status is that of its members (ok wins over abort
    in a block that mixes them, as :func:`partition` may do with ``ignore_status``).
    With ``drop_inert_tau`` the ``tau``-loops a block gets are dropped (right for
    branching quotients).

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
    >>> q = quotient(lts, [0, 0, 1], drop_inert_tau=True)
    >>> q.num_states, list(q.transitions())
    (2, [(0, 'a', 1)])
    """
    check_lts(lts)
    check_bool(drop_inert_tau, "drop_inert_tau")
    arr = np.asarray(blocks)
    if arr.shape != (lts.num_states,) or not np.issubdtype(arr.dtype, np.integer):
        raise RSValueError(f"blocks must be {lts.num_states} integers, one per state")
    blk = canonical(arr.astype(np.int64))
    k = int(blk.max()) + 1
    running = np.bincount(blk, weights=(lts.status == 0), minlength=k)
    sizes = np.bincount(blk, minlength=k)
    if np.any((running > 0) & (running < sizes)):
        raise RSValueError("blocks puts a running state and an ended state in one block")
    status = np.zeros(k, dtype=np.int8)
    np.maximum.at(status, blk, np.where(lts.status == ABORT, ABORT, 0).astype(np.int8))
    has_ok = np.bincount(blk, weights=(lts.status == OK), minlength=k) > 0
    status[has_ok] = OK
    s, a, t = blk[lts.src], lts.lab, blk[lts.dst]
    if drop_inert_tau:
        keep = ~((a == tau_id(lts)) & (s == t))
        s, a, t = s[keep], a[keep], t[keep]
    if s.size:
        trip = unique_triples(s, a, t, k, len(lts.labels))
        s, a, t = trip[:, 0], trip[:, 1], trip[:, 2]
    return LTS(
        labels=lts.labels,
        initial=int(blk[lts.initial]),
        status=status,
        src=s.astype(np.int64),
        lab=a.astype(np.int64),
        dst=t.astype(np.int64),
        complete=lts.complete,
    )


def minimize(
    lts: LTS,
    equivalence: str = "strong",
    ignore_status: bool = False,
    method: str | None = None,
) -> LTS:
    """The quotient of ``lts`` by the chosen equivalence.

    For ``"trace"`` the result is the minimal deterministic LTS with the same traces
    (see :func:`robotschemas.equivalence.traces.determinize`), not a quotient.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2), (0, "a", 2)])
    >>> minimize(lts).num_states, minimize(lts, "branching").num_states
    (3, 2)
    """
    return minimize_with_blocks(lts, equivalence, ignore_status, method)[1]


def minimize_with_blocks(
    lts: LTS,
    equivalence: str = "strong",
    ignore_status: bool = False,
    method: str | None = None,
) -> tuple[IntArray, LTS]:
    """The classes of ``lts`` (as :func:`partition`) and the minimised LTS, refined once.

    For ``"trace"`` the classes are those of :func:`partition` and the LTS that of
    :func:`minimize` (two computations: the classes of a non-deterministic LTS are
    not the states of its minimal deterministic one).

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
    >>> blocks, small = minimize_with_blocks(lts, "branching")
    >>> blocks.tolist(), small.num_states
    ([0, 0, 1], 2)
    """
    check_lts(lts)
    equivalence = check_equivalence(equivalence)
    ignore_status = check_bool(ignore_status, "ignore_status")
    if equivalence == "trace":
        check_method("trace", method)
        auto = determinize(lts, ignore_status)
        small = quotient(auto, strong_signature(auto, ignore_status=ignore_status))
        return trace_partition(lts, ignore_status=ignore_status), small
    blocks = _pick(lts, equivalence, method)(lts, ignore_status=ignore_status)
    return blocks, quotient(lts, blocks, drop_inert_tau=equivalence == "branching")
