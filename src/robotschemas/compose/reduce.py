"""Minimising an open system modulo an equivalence that composition preserves.

``docs/design.md`` (section "Compositional minimisation") argues which equivalences
are congruences for the composition of :mod:`.product`; this module computes them with
the partition refinement of :mod:`robotschemas.equivalence`:

* ``"strong"``: strong bisimilarity, a congruence in timed and untimed mode alike;
* ``"branching"``: *divergence-preserving* branching bisimilarity (status respected),
  and, in timed mode, with the *ready set* of every state as a state predicate: the set
  of port moves (``p?v``, ``q!v``, the ends of pending transfers) enabled at once.  An
  internal step that changes the ready set is therefore never inert.  That is what
  maximal progress needs: whether a composition may ``tick`` depends on which transfers
  are enabled *now*.  At the plan's root no move waits for a partner, so the last
  minimisation drops the predicate (``ready=False``).

Both extras are computed by relabelling, so the refinement itself is the library's
branching bisimilarity: an internal step between states of different ready sets is
renamed ``~tau`` (a visible label: never inert, matched only by an internal step
between the same two classes), and every state on a cycle of internal steps (within
one status and ready set) gets a ``~div`` self-loop (divergence is then observable:
a state that can stay busy forever is never identified with one that cannot).  In the
quotient both become ``tau`` again; a ``~div`` loop is the ``tau`` self-loop that keeps
the divergence in the result, so that "can get stuck" and "must terminate" are answered
as on the whole LTS.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> import numpy as np
>>> from robotschemas.compose.open_lts import Open, Action
>>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "tau", 1), (0, "a?1", 2)])
>>> acts = tuple(Action("tau") if t == "tau" else Action("in", "a", "1") for t in lts.labels)
>>> o = Open(lts, acts, np.zeros(1, dtype=np.int64), False, {}, str)
>>> small = reduce_open(o, "branching", ready=False)
>>> small.num_states, sorted(small.lts.transitions())
(3, [(0, 'a?1', 2), (0, 'tau', 1), (1, 'tau', 1)])
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..equivalence._common import csr, gather_ranges, unique_triples
from ..equivalence.branching import collapse_tau_cycles
from ..equivalence.minimize import partition, quotient
from ..errors import RSValueError
from ..semantics.lts import LTS, TAU
from .open_lts import Action, Open, restrict_open

__all__ = ["DIVERGES", "EQUIVALENCES", "UNSTABLE_TAU", "minimize_divergence", "ready_classes",
           "reduce_open"]

IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

EQUIVALENCES = ("branching", "strong")
#: an internal step between states of different ready sets (never inert)
UNSTABLE_TAU = "~tau"
#: the self-loop of a state that can do internal steps forever
DIVERGES = "~div"

_M1, _M2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)


def _mix(x: npt.NDArray[np.uint64]) -> npt.NDArray[np.uint64]:
    with np.errstate(over="ignore"):
        x = (x ^ (x >> np.uint64(30))) * _M1
        x = (x ^ (x >> np.uint64(27))) * _M2
        return x ^ (x >> np.uint64(31))


def ready_classes(o: Open, src: IntArray, dst: IntArray) -> BoolArray:
    """For the steps ``src[i] -> dst[i]``: whether the two states have the same ready
    set (the port moves they can take at once).  Exact: a 64-bit hash of each set, then
    the sets of the pairs whose hashes agree compared element by element."""
    lts = o.lts
    n = lts.num_states
    iface = np.asarray([a.interface for a in o.actions], dtype=np.bool_)
    m = iface[lts.lab] if lts.lab.size else np.zeros(0, dtype=np.bool_)
    nlab = max(1, len(o.actions))
    pairs = np.unique(lts.src[m] * nlab + lts.lab[m])  # sorted by (state, label)
    state, label = pairs // nlab, pairs % nlab
    h = np.zeros(n, dtype=np.uint64)
    np.add.at(h, state, _mix(label.astype(np.uint64) + np.uint64(0x9E3779B97F4A7C15)))
    size = np.bincount(state, minlength=n)
    same: BoolArray = (h[src] == h[dst]) & (size[src] == size[dst])
    check = np.flatnonzero(same & (size[src] > 0))
    if check.size:
        _, off = csr(state, n)
        ps, seg = gather_ranges(off[src[check]], size[src[check]])
        pd, _ = gather_ranges(off[dst[check]], size[dst[check]])
        wrong = np.zeros(check.shape[0], dtype=np.bool_)
        wrong[seg[label[ps] != label[pd]]] = True
        same[check[wrong]] = False  # pragma: no cover - needs a 64-bit hash collision
    return same


def _with_label(o: Open, text: str) -> tuple[list[Action], int]:
    actions = list(o.actions)
    for i, a in enumerate(actions):
        if a.text == text:
            return actions, i
    kind = "tau" if text == TAU else "mark"
    actions.append(Action(kind, text if kind == "mark" else ""))
    return actions, len(actions) - 1


def _marked(o: Open, ready: bool) -> tuple[Open, IntArray]:
    """``o`` with ``~tau`` and ``~div`` (module doc), its tau cycles collapsed; and the
    map from ``o``'s states to the collapsed ones."""
    lts = o.lts
    actions, tau = _with_label(o, TAU)
    lab = lts.lab.copy()
    is_tau = lab == tau
    if ready and is_tau.any():
        steps = np.flatnonzero(is_tau)
        unstable = steps[~ready_classes(o, lts.src[steps], lts.dst[steps])]
        if unstable.size:
            actions.append(Action("mark", UNSTABLE_TAU))
            lab[unstable] = len(actions) - 1
    texts = tuple(a.text for a in actions)
    relabelled = LTS(texts, lts.initial, lts.status, lts.src, lab, lts.dst, lts.complete)
    small, where = collapse_tau_cycles(relabelled)
    n_small = small.num_states
    # a state diverges when its component has several states or a tau self-loop
    size = np.bincount(where, minlength=n_small)
    loops = (lab == tau) & (lts.src == lts.dst)
    diverges = size > 1
    diverges[where[lts.src[loops]]] = True
    src, slab, dst = small.src, small.lab, small.dst
    if diverges.any():
        actions.append(Action("mark", DIVERGES))
        d = np.flatnonzero(diverges)
        src = np.concatenate([src, d])
        slab = np.concatenate([slab, np.full(d.shape[0], len(actions) - 1, dtype=np.int64)])
        dst = np.concatenate([dst, d])
    texts = tuple(a.text for a in actions)
    marked = LTS(texts, small.initial, small.status, src, slab, dst, small.complete)
    inner = o.describe
    rep = np.zeros(n_small, dtype=np.int64)
    rep[where[::-1]] = np.arange(lts.num_states - 1, -1, -1, dtype=np.int64)
    return (Open(marked, tuple(actions), np.unique(where[o.initials]), o.many, o.outputs,
                 lambda s: inner(int(rep[s]))), where)


def _unmarked(o: Open) -> Open:
    """``~tau`` and ``~div`` back to ``tau``, duplicate transitions merged."""
    actions = list(o.actions)
    texts = [a.text for a in actions]
    if UNSTABLE_TAU not in texts and DIVERGES not in texts:
        return o
    if TAU not in texts:
        actions.append(Action("tau"))
        texts.append(TAU)
    tau = texts.index(TAU)
    remap = np.arange(len(actions), dtype=np.int64)
    for text in (UNSTABLE_TAU, DIVERGES):
        if text in texts:
            remap[texts.index(text)] = tau
    lts = o.lts
    lab = remap[lts.lab]
    trip = unique_triples(lts.src, lab, lts.dst, lts.num_states, len(actions))
    moved = LTS(tuple(texts), lts.initial, lts.status, trip[:, 0].copy(), trip[:, 1].copy(),
                trip[:, 2].copy(), lts.complete)
    keep = np.ones(trip.shape[0], dtype=np.bool_)
    return restrict_open(Open(moved, tuple(actions), o.initials, o.many, o.outputs,
                              o.describe), keep)


def reduce_open(o: Open, equivalence: str = "branching", *, ready: bool) -> Open:
    """The quotient of ``o`` by ``equivalence`` (module doc); ``ready``: keep the ready
    sets too (timed mode, below the root).  The initial states become their classes."""
    if equivalence not in EQUIVALENCES:
        raise RSValueError(f"equivalence must be one of {', '.join(EQUIVALENCES)}")
    if equivalence == "strong":
        blocks = partition(o.lts, "strong")
        small = quotient(o.lts, blocks)
        return _from_blocks(o, small, blocks, o.actions)
    marked, _ = _marked(o, ready)
    blocks = partition(marked.lts, "branching")
    small = quotient(marked.lts, blocks, drop_inert_tau=True)
    return _unmarked(_from_blocks(marked, small, blocks, marked.actions))


def _from_blocks(o: Open, small: LTS, blocks: IntArray, actions: tuple[Action, ...]
                 ) -> Open:
    k = small.num_states
    rep = np.zeros(k, dtype=np.int64)
    rep[blocks[::-1]] = np.arange(o.num_states - 1, -1, -1, dtype=np.int64)
    inner = o.describe
    initials = np.unique(blocks[o.initials])
    lts = LTS(small.labels, int(initials[0]), small.status, small.src, small.lab, small.dst,
              o.lts.complete)
    return restrict_open(Open(lts, actions, initials, o.many, o.outputs,
                              lambda s: inner(int(rep[s]))))


def minimize_divergence(lts: LTS) -> LTS:
    """The quotient of a plain LTS modulo divergence-preserving branching bisimilarity
    (status respected; every label but ``tau`` visible): what :func:`reduce_open` does
    at the plan's root, for an LTS from anywhere (the explorer's, to compare with).

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> loop = LTS.from_edges(2, [(0, "tau", 1), (1, "tau", 0)])
    >>> minimize_divergence(loop).num_states, list(minimize_divergence(loop).transitions())
    (1, [(0, 'tau', 0)])
    """
    kinds = {TAU: Action("tau")}
    actions = tuple(kinds.get(t, Action("vis", t)) for t in lts.labels)
    start = np.array([lts.initial], dtype=np.int64)
    o = Open(lts, actions, start, False, {}, str)
    return reduce_open(o, "branching", ready=False).lts
