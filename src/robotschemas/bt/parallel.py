"""``Parallel`` and ``ParallelAll`` as RS terms (``docs/bt.md``).

``Parallel`` with ``failure_count`` 1 and ``success_count`` 1 is the race ``c1 # ... #
cn``; with ``success_count`` n, each child signals its success and a network of ``IN``
collects them all; otherwise each child reports its end on a port of its own and an
automaton counts the reports.  ``ParallelAll`` with ``max_failures`` 1 is the network
``(c1, ..., cn)``; otherwise an automaton waits for every report.  Negative counts mean
n + 1 + count, as in BehaviorTree.CPP; a count above n is refused, as there.
"""

from __future__ import annotations

from .blocks import Handler, NodeMapper, Scope, children, define, err, int_attr, report
from .model import Element

__all__ = ["HANDLERS", "parallel", "parallel_all"]


def _threshold(el: Element, attr: str, default: int, n: int) -> int:
    t = int_attr(el, attr, default)
    return max(n + t + 1, 0) if t < 0 else t


def parallel(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Parallel`` with ``success_count`` and ``failure_count``."""
    kids = children(m, el, sc, "NULL")
    n = len(kids)
    s = _threshold(el, "success_count", -1, n)
    f = _threshold(el, "failure_count", 1, n)
    if n < s:
        raise err(el, f"<Parallel> success_count {s} is more than its {n} children: "
                  "it can never succeed (BehaviorTree.CPP refuses it)")
    if n < f:
        raise err(el, f"<Parallel> failure_count {f} is more than its {n} children: "
                  "it can never fail (BehaviorTree.CPP refuses it)")
    if s == 0:
        return define(m, el, sc, "NULL")
    if f == 0:
        return define(m, el, sc, "ABORT")
    if f == 1 and s == 1:
        return define(m, el, sc, " # ".join(kids))
    if f == 1:
        ports = [m.prog.port("d") for _ in kids]
        wrapped = [f"({c} : OUT[{p}, 1] : {m.prog.hang()})"
                   for c, p in zip(kids, ports, strict=True)]
        if s == n:
            count = "(" + ", ".join(f"IN[{p}]<{p}_v>" for p in ports) + ")"
        else:
            count = _counter(m, el, sc, ports, [], s, 1, n)
        return define(m, el, sc, " # ".join([*wrapped, count]))
    oks = [m.prog.port("s") for _ in kids]
    kos = [m.prog.port("f") for _ in kids]
    wrapped = [report(m.prog, c, o, x) for c, o, x in zip(kids, oks, kos, strict=True)]
    count = _counter(m, el, sc, oks, kos, s, f, n)
    return define(m, el, sc, " # ".join([*wrapped, count]))


def _counter(m: NodeMapper, el: Element, sc: Scope, oks: list[str], kos: list[str], s: int,
             f: int, n: int, wait_all: bool = False) -> str:
    """An automaton that counts the children's reports: ok at ``s`` successes,
    abort at ``f`` failures or when ``s`` successes are no longer possible (or,
    ``wait_all``: when all have reported, abort iff ``f`` or more failed)."""
    name = m.prog.fresh(f"{sc.prefix}_L{el.span.line}_Count")
    ins = ", ".join([*oks, *kos])
    lines = [f"automaton {name}({ins})() {{", "    initial c[0, 0]", "    ok yes",
             "    abort no"]
    for p in oks:
        if wait_all:
            lines.append(f"    c[a, b] -> c[a + 1, b] when a + b + 1 < {n} : {p}?x")
            lines.append(f"    c[a, b] -> yes when a + b + 1 >= {n} and b < {f} : {p}?x")
            lines.append(f"    c[a, b] -> no when a + b + 1 >= {n} and b >= {f} : {p}?x")
        else:
            lines.append(f"    c[a, b] -> c[a + 1, b] when a + 1 < {s} : {p}?x")
            lines.append(f"    c[a, b] -> yes when a + 1 >= {s} : {p}?x")
    for p in kos:
        if wait_all:
            lines.append(f"    c[a, b] -> c[a, b + 1] when a + b + 1 < {n} : {p}?x")
            lines.append(f"    c[a, b] -> yes when a + b + 1 >= {n} and b + 1 < {f} "
                         f": {p}?x")
            lines.append(f"    c[a, b] -> no when a + b + 1 >= {n} and b + 1 >= {f} "
                         f": {p}?x")
        else:
            lines.append(f"    c[a, b] -> c[a, b + 1] when b + 1 < {f} and "
                         f"{n} - (b + 1) >= {s} : {p}?x")
            lines.append(f"    c[a, b] -> no when b + 1 >= {f} or {n} - (b + 1) < {s} "
                         f": {p}?x")
    lines.append("}")
    m.prog.automata.append("\n".join(lines))
    return name


def parallel_all(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``ParallelAll``: every child to its end; failure iff ``max_failures`` failed."""
    kids = children(m, el, sc, "NULL")
    n = len(kids)
    f = _threshold(el, "max_failures", 1, n)
    if n < f:
        raise err(el, f"<ParallelAll> max_failures {f} is more than its {n} "
                  "children: it can never fail (BehaviorTree.CPP refuses it)")
    if not kids:
        return define(m, el, sc, "NULL" if f > 0 else "ABORT")
    if f == 1:
        return define(m, el, sc, f"({', '.join(kids)})" if n > 1 else kids[0])
    done = "(" + ", ".join(f"({c} ; NULL)" for c in kids) + ")" if n > 1 \
        else f"({kids[0]} ; NULL)"
    if f <= 0:
        return define(m, el, sc, f"{done} ; ABORT")
    oks = [m.prog.port("s") for _ in kids]
    kos = [m.prog.port("f") for _ in kids]
    wrapped = [report(m.prog, c, o, x) for c, o, x in zip(kids, oks, kos, strict=True)]
    count = _counter(m, el, sc, oks, kos, 0, f, n, wait_all=True)
    return define(m, el, sc, " # ".join([*wrapped, count]))


#: the node IDs this module maps
HANDLERS: dict[str, Handler] = {"Parallel": parallel, "ParallelAll": parallel_all}
