"""Definition 7, the static part: which subterms of a concurrent composition are one SI.

The outermost concurrent composition of a chain (nested networks, assemblages, ``##``
and ``#`` flattened) is a *scope*.  A subterm that occurs in two or more of its flattened
components is shared: instances and primitives are compared without their result names
and labels (:func:`share_key`), so ``Select[phi, N]<x>`` and ``Select[phi, N]<y>`` are
one SI, as in the paper's (21); inside a shared subterm nothing is shared again.  A
subterm one of whose ports is connected or hidden inside a component is left distinct
(with a warning).  The lowering pass (:mod:`.lower`) decides sharing here, once, for
both engines.

Examples
--------
>>> from robotschemas.syntax import ast as A
>>> a, b = A.Instance("A", results=("x",)), A.Instance("A", results=("y",))
>>> share_key(a) == share_key(b)
True
"""

from __future__ import annotations

from collections.abc import Callable

from ..syntax import ast as A
from ..syntax.interface import Interface, concurrent_parts, is_concurrent
from ..syntax.printer import format_term

__all__ = ["canonical_results", "share_key", "shareable_terms", "shared_occurrences",
           "short_text"]

Occurrences = dict[A.Term, list[tuple[int, A.Term]]]


def share_key(t: A.Term) -> A.Term:
    """What Definition 7 compares: the term, without the result names and label of an
    instance or primitive at its top (so ``Select<x>`` and ``Select<y>`` are one)."""
    if isinstance(t, A.Instance):
        return A.Instance(t.name, t.args, t.ins, t.outs)
    if isinstance(t, A.Primitive):
        return A.Primitive(t.name, t.args)
    return t


def canonical_results(t: A.Term) -> A.Term:
    """The shared SI's term: top-level results renamed ``__r0, __r1, ...``."""
    if isinstance(t, A.Instance):
        return A.Instance(t.name, t.args, t.ins, t.outs,
                          tuple(f"__r{i}" for i in range(len(t.results))))
    if isinstance(t, A.Primitive):
        return A.Primitive(t.name, t.args, tuple(f"__r{i}" for i in range(len(t.results))))
    return t


def short_text(t: A.Term, width: int = 40) -> str:
    """``t`` in RS notation, cut to ``width`` characters."""
    text = format_term(t)
    return text if len(text) <= width else text[:width - 3] + "..."


def shareable_terms(comps: list[A.Term], ifaces: list[Interface], outer: set[A.Term],
                    interface: Callable[[A.Term], Interface]
                    ) -> tuple[list[tuple[A.Term, A.Term]], list[str]]:
    """Definition 7 for a new scope over ``comps`` (with interfaces ``ifaces``): the
    ``(share key, sample occurrence)`` of every subterm that is one SI, and a warning
    for each subterm left distinct because one of its ports is connected or hidden
    inside a component (so it is not a port of that component)."""
    seen_in, occurrences = shared_occurrences(comps, outer)
    shared: list[tuple[A.Term, A.Term]] = []
    warnings: list[str] = []
    for k in seen_in:
        for d, s in occurrences[k]:
            inner = interface(s)
            if not (set(inner.ins) <= set(ifaces[d].ins)
                    and set(inner.outs) <= set(ifaces[d].outs)):
                warnings.append(
                    f"Definition 7 not applied to '{short_text(s)}': one of its ports is "
                    "connected or hidden inside a component, so the copies cannot be "
                    "one SI; they run as distinct SIs")
                break
        else:
            shared.append((k, occurrences[k][0][1]))
    return shared, warnings


def shared_occurrences(comps: list[A.Term], outer: set[A.Term]
                       ) -> tuple[dict[A.Term, set[int]], Occurrences]:
    """Definition 7 over the components of a new scope: the share keys that occur in two
    or more flattened components (``key -> flattened component numbers``) and each such
    key's outermost occurrences (``key -> [(component number, subterm)]``).  Keys in
    ``outer`` belong to an enclosing scope and are skipped; inside a shared subterm
    nothing is shared again, which is why the candidates are narrowed to a fixpoint."""
    flat: list[tuple[int, A.Term]] = []

    def flatten(t: A.Term, direct: int) -> None:
        stack = [t]
        while stack:
            s = stack.pop()
            if is_concurrent(s):
                stack.extend(reversed(concurrent_parts(s)[0]))
            else:
                flat.append((direct, s))

    for d, c in enumerate(comps):
        flatten(c, d)

    def count(candidates: set[A.Term] | None) -> tuple[dict[A.Term, set[int]], Occurrences]:
        seen: dict[A.Term, set[int]] = {}
        occ: Occurrences = {}
        for fi, (d, c) in enumerate(flat):
            stack = [c]
            while stack:
                s = stack.pop()
                k = share_key(s)
                if k not in outer:
                    seen.setdefault(k, set()).add(fi)
                    occ.setdefault(k, []).append((d, s))
                    if candidates is not None and k in candidates:
                        continue
                if isinstance(s, A.Compose):
                    stack.extend((s.right, s.left))
                elif isinstance(s, A.Network | A.Assemblage):
                    stack.extend(reversed(s.components))
        return seen, occ

    seen_in, occurrences = count(None)
    shared = {k for k, m in seen_in.items() if len(m) >= 2}
    while True:
        seen_in, occurrences = count(shared)
        again = {k for k in shared if len(seen_in.get(k, ())) >= 2}
        if again == shared:
            break
        shared = again
    return {k: v for k, v in seen_in.items() if k in shared}, occurrences
