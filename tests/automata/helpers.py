"""Helpers of the automata tests: hand-written LTSs and a strong comparison."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from robotschemas.equivalence import compare
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING


def lts(states: Sequence[str], edges: Iterable[tuple[str, str, str]],
        ok: Iterable[str] = (), abort: Iterable[str] = ()) -> LTS:
    """An LTS over named states; the first one is initial."""
    index = {n: i for i, n in enumerate(states)}
    ok_set, abort_set = set(ok), set(abort)
    status = [OK if n in ok_set else ABORT if n in abort_set else RUNNING for n in states]
    return LTS.from_edges(len(states), [(index[s], lab, index[t]) for s, lab, t in edges],
                          status=status)


def same(a: LTS, b: LTS) -> bool:
    """Strongly bisimilar, respecting status."""
    return compare(a, b, "strong").equal


def dump(g: LTS) -> str:
    names = ("", " ok", " abort")
    lines = [f"{s}{names[int(g.status[s])]}" for s in range(g.num_states)]
    return "\n".join(lines + [f"  {s} -{lab}-> {t}" for s, lab, t in sorted(g.transitions())])
