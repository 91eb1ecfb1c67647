"""Sequences, fallbacks and the branching control nodes as RS terms (``docs/bt.md``).

``Sequence`` is ``c1 : c2 : ... : cn``; ``SequenceWithMemory`` resumes at the child
that failed last (a hidden blackboard entry); ``Fallback`` is one status branch over
the list; the reactive nodes run a re-check loop of the earlier children beside the
running one; ``IfThenElse`` is a status branch; ``WhileDoElse`` re-checks its
condition at every tick and switches branches when it changes.  A skipped child
counts as success in a sequence and as failure in a fallback.
"""

from __future__ import annotations

from .blocks import (
    Handler,
    NodeMapper,
    Scope,
    children,
    define,
    err,
    first_success,
    memory_write,
    report,
    site_def,
    status_branch,
)
from .model import Element

__all__ = ["HANDLERS", "fallback", "if_then_else", "reactive_fallback", "reactive_sequence",
           "sequence", "while_do_else"]


def sequence(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Sequence``: ``c1 : ... : cn``; ``SequenceWithMemory`` starts again at the
    child that failed last."""
    kids = children(m, el, sc, "NULL")
    if el.tag not in ("SequenceWithMemory", "SequenceStar") or len(kids) < 2:
        return define(m, el, sc, " : ".join(kids) or "NULL")
    # the index of the failed child survives until the sequence succeeds: a hidden
    # blackboard entry; started again, the sequence goes on from that child
    key = f"(index of {sc.prefix}_L{el.span.line})"
    n = len(kids)
    m.board.initial[key] = 0
    line = el.span.line
    starts = [m.prog.fresh(f"{sc.prefix}_L{line}_From{i + 1}") for i in range(n)]
    done = memory_write(m, el, sc, key, 0, "Done")
    for i in range(n):
        fail = memory_write(m, el, sc, key, i, f"Failed{i + 1}")
        nxt = starts[i + 1] if i + 1 < n else done
        m.prog.define_as(starts[i], status_branch(m.prog, kids[i], nxt, f"{fail} : ABORT"),
                         f"{el.where} from child {i + 1} on")

    def evaluate(env: dict[str, object]) -> tuple[str, dict[str, object]]:
        return f"from{env.get(key, 0)}", env

    site = m.board.add(tuple(f"from{i}" for i in range(n)), (key,), (), evaluate,
                       el.where)
    m.board.leaf_keys.discard(key)
    start = site_def(m, el, sc, site, {f"from{i}": starts[i] for i in range(n)},
                     "Resume")
    return define(m, el, sc, start)


def fallback(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Fallback``: each child in turn until one succeeds."""
    kids = children(m, el, sc, "ABORT")
    body = first_success(m.prog, kids) if kids else "ABORT"
    return define(m, el, sc, body)


def reactive_sequence(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``ReactiveSequence``: children 1..j-1 again at every tick while child j runs."""
    kids = children(m, el, sc, "NULL")
    if not kids:
        return define(m, el, sc, "NULL")
    parts = [kids[0]]
    for j in range(1, len(kids)):
        loop = m.prog.fresh(f"{sc.prefix}_L{el.span.line}_Recheck")
        m.prog.define_as(loop, f"DELAY[1] ; ({' : '.join([*kids[:j], loop])})",
                         f"{el.where} re-check of children 1..{j} every tick")
        parts.append(f"({kids[j]} # {loop})")
    return define(m, el, sc, " : ".join(parts))


def reactive_fallback(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``ReactiveFallback``: child j halted when a re-check of 1..j-1 succeeds."""
    kids = children(m, el, sc, "ABORT")
    if not kids:
        return define(m, el, sc, "ABORT")
    racing = [kids[0]]
    for j in range(1, len(kids)):
        loop = m.prog.fresh(f"{sc.prefix}_L{el.span.line}_Recheck")
        k = m.prog.port()
        tries = [f"({c} : OUT[{k}, 1] : {m.prog.hang()})" for c in kids[:j]]
        m.prog.define_as(loop, f"DELAY[1] ; {' ; '.join([*tries, loop])}",
                         f"{el.where} re-check of children 1..{j} every tick")
        watch = m.prog.define(f"{sc.prefix}_L{el.span.line}_Watch",
                              f"IN[{k}]<{k}_v> # {loop}",
                              f"{el.where} ends ok when a child 1..{j} succeeds")
        racing.append(f"({kids[j]} # {watch})")
    return define(m, el, sc, first_success(m.prog, racing))


def if_then_else(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``IfThenElse``: the condition, then one branch (no else: failure)."""
    if len(el.children) not in (2, 3):
        raise err(el, f"<IfThenElse> must have 2 or 3 children, it has "
                  f"{len(el.children)}")
    kids = children(m, el, sc, sc.neutral)
    other = kids[2] if len(kids) == 3 else "ABORT"
    return define(m, el, sc, status_branch(m.prog, kids[0], kids[1], other))


def while_do_else(m: NodeMapper, el: Element, sc: Scope) -> str:
    """The condition at every tick: while it holds the do branch runs, else the
    else branch; when it changes, the running branch is halted and the other one
    starts afresh.  The branches report their end on two ports (read at the top,
    so that the phases follow each other in tail position: finitely many states)."""
    if len(el.children) not in (2, 3):
        raise err(el, f"<WhileDoElse> must have 2 or 3 children, it has "
                  f"{len(el.children)}")
    kids = children(m, el, sc, sc.neutral)
    cond, do = kids[0], kids[1]
    line = el.span.line
    p = m.prog
    ok, ko = p.port("ok"), p.port("ko")
    holds = p.fresh(f"{sc.prefix}_L{line}_WhileTrue")
    p.define_as(holds, f"DELAY[1] ; ({cond} : {holds})",
                f"{el.where} the condition at every tick, until it fails")
    do_phase = p.define(f"{sc.prefix}_L{line}_Do",
                        f"{report(p, do, ok, ko)} # ({holds} ; NULL)",
                        f"{el.where} the do branch, until the condition fails")
    if len(kids) == 3:
        inv = p.define(f"{sc.prefix}_L{line}_Not", status_branch(p, cond, "ABORT", "NULL"),
                       f"{el.where} the condition, inverted")
        fails = p.fresh(f"{sc.prefix}_L{line}_WhileFalse")
        p.define_as(fails, f"DELAY[1] ; ({inv} : {fails})",
                    f"{el.where} the condition at every tick, until it holds")
        else_phase = p.define(f"{sc.prefix}_L{line}_Else",
                              f"{report(p, kids[2], ok, ko)} # ({fails} ; NULL)",
                              f"{el.where} the else branch, until the condition holds")
    else:
        else_phase = p.define(f"{sc.prefix}_L{line}_Else",
                              f"OUT[{ko}, 1] : {p.hang()}",
                              f"{el.where} no else branch: failure")
    loop_do = p.fresh(f"{sc.prefix}_L{line}_FromDo")
    loop_else = p.fresh(f"{sc.prefix}_L{line}_FromElse")
    p.define_as(loop_do, f"{do_phase} ; {loop_else}", f"{el.where} do, then else, ...")
    p.define_as(loop_else, f"{else_phase} ; {loop_do}", f"{el.where} else, then do, ...")
    start = status_branch(p, cond, loop_do, loop_else)
    return define(m, el, sc, f"IN[{ok}]<{ok}_v> # (IN[{ko}]<{ko}_v> : ABORT) # "
                  f"({start})")


#: the node IDs this module maps
HANDLERS: dict[str, Handler] = {
    "Sequence": sequence, "SequenceWithMemory": sequence, "SequenceStar": sequence,
    "ReactiveSequence": reactive_sequence, "Fallback": fallback,
    "ReactiveFallback": reactive_fallback, "IfThenElse": if_then_else,
    "WhileDoElse": while_do_else,
}
