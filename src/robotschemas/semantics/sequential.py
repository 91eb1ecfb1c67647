"""Sequential-style nodes: ``;``, ``:`` (and through them ``::`` and ``:;``), and instances
of defined schemas.

``P ; Q`` runs P, then Q whatever P's status; ``P<v> : Q`` starts Q with P's bindings in
scope when P ends ok and ends abort at once when P aborts.  Both share ports by name (a
child's view is the parent's view), and both hand over to Q: once P has ended, the
state *is* Q's state (tail position) unless some of P's bindings must be kept for the
context, so a recursion such as ``X = A ; X`` has finitely many states.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from ..errors import NO_SPAN, RSRuntimeError, Span
from ..expressions import Value, evaluate
from ..syntax import ast as A
from .core import (
    ABORT,
    Binds,
    Ctx,
    Node,
    State,
    Step,
    View,
    collect,
    ended,
    is_ended,
    merge_binds,
    project,
    refresh,
)
from .rules import (
    MAX_ZERO_TIME_STARTS,
    ZeroTimeLoop,
    after_first,
    passes_bindings,
    zero_time_message,
)

__all__ = ["InstanceNode", "SeqNode", "ZeroTimeLoop"]


def _over_limit(ctx: Ctx, what: str, span: Span = NO_SPAN) -> bool:
    """Count one recursive start (the zero-time limit of the rule book): True when it
    passes the limit, which is then recorded as a run-time error (the start ends
    abort, as in the kernel)."""
    ctx.depth += 1
    if ctx.depth > MAX_ZERO_TIME_STARTS:
        ctx.depth -= 1
        ctx.problem(ZeroTimeLoop(zero_time_message(what), span))
        return True
    return False


class SeqNode(Node):
    """``P ; Q`` (``op == ";"``) or ``P : Q`` (``op == ":"``).

    States: ``(self, 0, p_state, env_values)`` while P runs, ``(self, 1, q_state, kept)``
    while Q runs and P's bindings ``kept`` are still needed; otherwise Q's own state.

    The recurring operators are built from their defining equations as a cycle: the
    ``:`` of ``P : (Q, P :: Q)`` or ``P : (Q ; P :; Q)`` is made with ``right=None`` and
    ``ports`` (Q's), and its right side is set once by :meth:`close_loop`, before the
    node is used; each start of such a node is a new round (a recursive start).
    """

    def __init__(self, op: str, left: Node, right: Node | None, env_vars: tuple[str, ...],
                 keep: frozenset[str], needed: frozenset[str], *, has_refs: bool = False,
                 loop: str = "", ports: tuple[tuple[str, ...], tuple[str, ...]] | None = None,
                 reduce: bool = True) -> None:
        self.op = op
        self.left = left
        self.loop = loop  # "::" or ":;" for the ':' of a recurring operator
        if right is not None:
            self.right = right
            ports = (right.ins, right.outs)
        assert ports is not None
        self.env_vars = env_vars  # caller names the right side reads
        self.keep = keep  # names bound by P that the context needs from the whole
        self.needed = needed
        self.has_refs = has_refs
        #: tail handover: once P has ended and none of its bindings is kept, the state
        #: is Q's (False keeps the sequence's own state: the reductions property test)
        self.reduce = reduce
        self.ins = tuple(dict.fromkeys((*left.ins, *ports[0])))
        self.outs = tuple(dict.fromkeys((*left.outs, *ports[1])))

    def close_loop(self, right: Node) -> None:
        """Set the right side of a recurring operator's ``:`` (see the class doc)."""
        assert self.loop and not hasattr(self, "right")  # set once, before any start
        self.right = right

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        if self.loop:
            if _over_limit(ctx, f"'{self.loop}'"):
                return [ended(ABORT)]
            try:
                return self._start(env, ctx)
            finally:
                ctx.depth -= 1
        return self._start(env, ctx)

    def _start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        envv = tuple(env.get(v) for v in self.env_vars)
        out: list[State] = []
        for ls in self.left.start(env, ctx):
            if is_ended(ls):
                out.extend(self._handover(ls, envv, ctx))
            else:
                out.append((self, 0, ls, envv))
        return out

    def _handover(self, ls: State, envv: tuple[Value | None, ...], ctx: Ctx) -> list[State]:
        _, status, lbinds = ls
        kept = project(lbinds, self.keep)
        stop = after_first(self.op, status)
        if stop is not None:  # the whole ends with P's status (ABORT, or KILLED)
            return [ended(stop, project(lbinds, self.needed))]
        env = {k: v for k, v in zip(self.env_vars, envv, strict=True) if v is not None}
        if passes_bindings(self.op):
            env.update(lbinds)
        firsts = self.right.start(env, ctx)
        out: list[State] = []
        for rs in firsts:
            if is_ended(rs):
                out.append(ended(rs[1], project(merge_binds(kept, rs[2]), self.needed)))
            elif kept or not self.reduce:
                out.append((self, 1, rs, kept))
            else:
                out.append(rs)
        return out

    def _wrap(self, st: State, child: State, ctx: Ctx) -> list[State]:
        if st[1] == 0:
            if is_ended(child):
                return self._handover(child, st[3], ctx)
            return [(self, 0, child, st[3])]
        if is_ended(child):
            return [ended(child[1], project(merge_binds(st[3], child[2]), self.needed))]
        return [(self, 1, child, st[3])]

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        child = st[2]
        return [(lab, w, eff, urg)
                for lab, ns, eff, urg in child[0].steps(child, view, ctx)
                for w in self._wrap(st, ns, ctx)]

    def tick(self, st: State, ctx: Ctx) -> list[State]:
        child = st[2]
        return [w for ns in child[0].tick(child, ctx) for w in self._wrap(st, ns, ctx)]

    def refresh(self, st: State, ctx: Ctx) -> list[State]:
        child = st[2]
        nexts = refresh(child, ctx)
        if nexts == [child]:
            return [st]
        return [w for ns in nexts for w in self._wrap(st, ns, ctx)]

    def collect_refs(self, st: State, out: dict[Any, int]) -> None:
        collect(st[2], out)

    def kill(self, st: State, ctx: Ctx) -> Binds:
        if not self.needed:
            return ()
        child = st[2]
        binds = child[0].kill(child, ctx)
        if st[1] == 1:
            binds = merge_binds(st[3], binds)
        return project(binds, self.needed)

    def describe(self, st: State) -> str:
        child = st[2]
        inner = child[0].describe(child)
        return f"({inner}) {self.op} ..." if st[1] == 0 else inner

    def live(self, st: State) -> int:
        child = st[2]
        return int(child[0].live(child))

    def alive_schemas(self, st: State, out: set[str]) -> None:
        child = st[2]
        child[0].alive_schemas(child, out)


class InstanceNode(Node):
    """An SI of a defined schema: evaluates the arguments, starts the body.

    A state of its own, ``(self, body_state)``, exists only when the instance renames
    results (``D<x>``) that the context needs, or when EXISTS must see the SI alive;
    otherwise the body's state stands for the instance.
    """

    def __init__(self, schema: str, params: tuple[str, ...], args: tuple[A.Expr, ...],
                 body: Callable[[], Node], result_map: tuple[tuple[str, str], ...],
                 needed: frozenset[str], track: bool, ins: tuple[str, ...],
                 outs: tuple[str, ...], base_env: Mapping[str, Value] | None = None,
                 map_results: bool = True, recursive: bool = False, reduce: bool = True
                 ) -> None:
        self.schema = schema
        self.base_env = dict(base_env or {})
        self.map_results = map_results
        self.params = params
        self.args = args
        self._body = body
        self._node: Node | None = None
        self.result_map = tuple((d, i) for d, i in result_map if i in needed)
        self.needed = needed
        self.schema_name = schema if track else None
        # the body's state stands for the instance unless the instance has something of
        # its own to keep (False: always, the reductions property test)
        self.wrap = (bool(self.result_map) and map_results) or track or not reduce
        self.ins = ins
        self.outs = outs
        self.recursive = recursive  # a definition that can reach itself

    @property
    def body(self) -> Node:
        if self._node is None:
            self._node = self._body()
        return self._node

    def _map(self, binds: Binds) -> Binds:
        if not self.map_results:
            return binds
        d = dict(binds)
        return tuple(sorted((i, d[b]) for b, i in self.result_map if b in d))

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        try:
            body_env = dict(self.base_env)
            body_env.update(
                (p, evaluate(a, env)) for p, a in zip(self.params, self.args, strict=True))
        except RSRuntimeError as err:
            ctx.problem(err)
            return [ended(ABORT)]
        if not self.recursive:
            return [self._wrapped(bs) for bs in self.body.start(body_env, ctx)]
        if _over_limit(ctx, f"'{self.schema}'"):
            return [ended(ABORT)]
        try:
            firsts = self.body.start(body_env, ctx)
        finally:
            ctx.depth -= 1
        return [self._wrapped(bs) for bs in firsts]

    def _wrapped(self, bs: State) -> State:
        if is_ended(bs):
            return ended(bs[1], self._map(bs[2]))
        return (self, bs) if self.wrap else bs

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        child = st[1]
        return [(lab, self._wrapped(ns), eff, urg)
                for lab, ns, eff, urg in child[0].steps(child, view, ctx)]

    def tick(self, st: State, ctx: Ctx) -> list[State]:
        child = st[1]
        return [self._wrapped(ns) for ns in child[0].tick(child, ctx)]

    def kill(self, st: State, ctx: Ctx) -> Binds:
        if not self.needed:
            return ()
        child = st[1]
        return self._map(child[0].kill(child, ctx))

    def describe(self, st: State) -> str:
        child = st[1]
        return f"{self.schema}{{{child[0].describe(child)}}}"

    def live(self, st: State) -> int:
        child = st[1]
        return int(child[0].live(child))

    def alive_schemas(self, st: State, out: set[str]) -> None:
        if self.schema_name is not None:
            out.add(self.schema_name)
        child = st[1]
        child[0].alive_schemas(child, out)

